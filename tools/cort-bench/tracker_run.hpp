#pragma once
// The timed loop every tracker benchmark shares: one iteration is one Tracker::step on the next
// frame of a scene. The tracker first steps `warmup` frames untimed, so that timing starts with
// tracks alive; at the end of the scene it starts again with a fresh tracker and another warm-up,
// both outside the timing. Writes FrameStatistics' counters and items = frames.

#include <benchmark/benchmark.h>

#include <vector>

#include "cort/tracker/detection.hpp"
#include "cort/tracker/tracker_config.hpp"

namespace cort::bench {

// Large enough for 10,000 objects in one group: a benchmark measures the tracker, and these
// bounds are a service's protection against input that is not a benchmark's business.
void liftFrameLimits(TrackerConfig& config);

void runTrackerFrames(benchmark::State& state, const TrackerConfig& config, const std::vector<Frame>& frames,
                      int warmup);

}  // namespace cort::bench
