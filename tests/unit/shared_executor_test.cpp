// Several Trackers on one Executor (the tracker service's streams on its WorkerPool): stepped one
// after another, as tasks of one batch (their groups then run inline), or from several threads at
// once, they give exactly what each Tracker gives alone, for 1, 2 and 8 threads.

#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/tracker.hpp"
#include "cort/tracker/worker_pool.hpp"
#include "unit/track_report_checks.hpp"

namespace cort {
namespace {

using testing::RunReports;

const std::vector<std::string> kClasses = {"Car", "Van", "Pedestrian", "Cyclist"};

std::vector<synth::Scene> scenes() {
  std::vector<synth::Scene> out;
  for (std::uint32_t seed : {21u, 22u, 23u}) {
    synth::SceneSpec spec;
    spec.objects_per_class = {6, 2, 5, 3};
    spec.frames = 120;
    spec.seed = seed;
    out.push_back(synth::generateScene(spec, ClassNames(kClasses)));
  }
  return out;
}

TrackerConfig config(int threads) {
  TrackerConfig c;
  c.classes = kClasses;
  c.threads = threads;
  c.parallel_min_pairs = 0;  // every frame goes through the executor
  return c;
}

RunReports alone(const synth::Scene& scene) {
  Tracker tracker(config(1));
  RunReports out;
  for (const Frame& f : scene.detections.frames) out.push_back(tracker.step(f).tracks);
  return out;
}

enum class Schedule { OneAfterAnother, TasksOfOneBatch, SeveralThreads };

std::vector<RunReports> shared(const std::vector<synth::Scene>& scenes, int threads, Schedule schedule) {
  WorkerPool pool(threads);
  std::vector<std::unique_ptr<Tracker>> trackers;
  for (std::size_t i = 0; i < scenes.size(); ++i) trackers.push_back(std::make_unique<Tracker>(config(threads), pool));
  std::vector<RunReports> out(scenes.size());
  const std::size_t frames = scenes[0].detections.frames.size();
  const auto stepOne = [&](std::size_t s, std::size_t f) {
    out[s].push_back(trackers[s]->step(scenes[s].detections.frames[f]).tracks);
  };
  switch (schedule) {
    case Schedule::OneAfterAnother:
      for (std::size_t f = 0; f < frames; ++f)
        for (std::size_t s = 0; s < scenes.size(); ++s) stepOne(s, f);
      break;
    case Schedule::TasksOfOneBatch:  // a nested batch: each Tracker's groups run inline
      for (std::size_t f = 0; f < frames; ++f)
        pool.run(static_cast<int>(scenes.size()), [&](int s) { stepOne(static_cast<std::size_t>(s), f); });
      break;
    case Schedule::SeveralThreads: {  // concurrent batches: one gets the workers, the others run inline
      std::vector<std::thread> callers;
      for (std::size_t s = 0; s < scenes.size(); ++s)
        callers.emplace_back([&, s] {
          for (std::size_t f = 0; f < frames; ++f) stepOne(s, f);
        });
      for (auto& c : callers) c.join();
      break;
    }
  }
  return out;
}

TEST(SharedExecutor, TrackersOnOnePoolGiveWhatEachGivesAlone) {
  const auto input = scenes();
  std::vector<RunReports> want;
  for (const auto& scene : input) want.push_back(alone(scene));
  for (int threads : {1, 2, 8}) {
    for (Schedule schedule : {Schedule::OneAfterAnother, Schedule::TasksOfOneBatch, Schedule::SeveralThreads}) {
      SCOPED_TRACE("threads " + std::to_string(threads) + ", schedule " + std::to_string(static_cast<int>(schedule)));
      const std::vector<RunReports> got = shared(input, threads, schedule);
      for (std::size_t s = 0; s < input.size(); ++s) {
        SCOPED_TRACE("scene " + std::to_string(s));
        testing::expectSameRuns(got[s], want[s]);
      }
    }
  }
}

TEST(SharedExecutor, ATrackerReportsTheExecutorsThreads) {
  WorkerPool pool(3);
  EXPECT_EQ(Tracker(config(1), pool).threads(), 3);
  // Alone, a Tracker's own pool has at most one thread per group (4 here).
  EXPECT_EQ(Tracker(config(8)).threads(), 4);
}

}  // namespace
}  // namespace cort
