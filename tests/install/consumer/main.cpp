// Steps a cort::Tracker over two frames of two objects and checks what a consumer of the
// installed library relies on: both confirmed at once (in_patience 0), ids 1 and 2, kept in the
// second frame. Prints "consumer: ok ..." and exits 0, or says what differed and exits 1.
#include <cstdio>
#include <vector>

#include "cort/tracker/tracker.hpp"

int main() {
  cort::TrackerConfig config;
  config.classes = {"car", "pedestrian"};
  config.lifecycle.in_patience = 0;
  cort::Tracker tracker(config);

  std::vector<std::vector<std::uint64_t>> ids;
  for (int frame = 0; frame < 2; ++frame) {
    cort::Frame f;
    f.number = frame;
    f.detections = {{0, 0.9f, cort::Box::fromXywh(100 + 2 * frame, 100, 50, 30)},
                    {1, 0.8f, cort::Box::fromXywh(300, 120 + frame, 20, 60)}};
    const cort::FrameResult result = tracker.step(f);
    std::vector<std::uint64_t> reported;
    for (const cort::TrackReport& t : result.tracks)
      if (cort::isReported(t, config.output)) reported.push_back(t.id);
    ids.push_back(reported);
  }
  const std::vector<std::uint64_t> expected{1, 2};
  if (ids[0] != expected || ids[1] != expected) {
    std::fprintf(stderr, "consumer: expected tracks 1 and 2 in both frames, got %zu and %zu tracks\n", ids[0].size(),
                 ids[1].size());
    return 1;
  }
  std::printf("consumer: ok, tracks 1 and 2 in both frames\n");
  return 0;
}
