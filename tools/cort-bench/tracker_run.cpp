#include "tracker_run.hpp"

#include <algorithm>
#include <memory>

#include "cort/tracker/tracker.hpp"
#include "frame_statistics.hpp"

namespace cort::bench {

void liftFrameLimits(TrackerConfig& config) {
  config.limits.max_detections = 1 << 20;
  config.limits.max_cost_cells = 1 << 30;
}

void runTrackerFrames(benchmark::State& state, const TrackerConfig& config, const std::vector<Frame>& frames,
                      int warmup) {
  warmup = std::clamp(warmup, 0, static_cast<int>(frames.size()) - 1);
  std::unique_ptr<Tracker> tracker;
  std::size_t f = 0;
  const auto restart = [&] {
    tracker = std::make_unique<Tracker>(config);
    for (f = 0; f < static_cast<std::size_t>(warmup); ++f) tracker->step(frames[f]);
  };
  restart();
  FrameStatistics statistics;
  for (auto _ : state) {
    if (f == frames.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    const FrameResult& r = tracker->step(frames[f]);
    statistics.add(r);
    benchmark::DoNotOptimize(r.tracks.data());
    ++f;
  }
  statistics.writeCounters(state);
  state.SetItemsProcessed(state.iterations());
}

}  // namespace cort::bench
