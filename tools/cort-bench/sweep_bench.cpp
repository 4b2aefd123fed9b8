#include "sweep_bench.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "assignment_variant.hpp"
#include "bench_scene.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "tracker_run.hpp"

namespace cort::bench {
namespace {

constexpr int kWarmupFrames = 5;
constexpr int kMaxSceneFrames = 300;  // longer runs go round the scene again, with a fresh tracker

// Where the objects stand. Spread: the 10,000 objects at 15360x8640, and fewer objects
// on a proportionally smaller image (the same density, 16:9). Crowded: KITTI's 1242x375 whatever
// the count, where from a few hundred objects on nearly every box overlaps many.
enum class Geometry { Spread, Crowded };

const char* toString(Geometry g) { return g == Geometry::Spread ? "spread" : "crowded"; }

void imageSize(Geometry g, int objects, double& width, double& height) {
  if (g == Geometry::Crowded) {
    width = 1242;
    height = 375;
    return;
  }
  const double scale = std::sqrt(static_cast<double>(objects) / 10000.0);
  width = std::round(15360.0 * scale);
  height = std::round(8640.0 * scale);
}

struct ThreadSetup {
  const char* name;  // "1", "2", "2-always-pool"
  int threads;
  int parallel_min_pairs;
};

const int kDefaultMinPairs = TrackerConfig{}.parallel_min_pairs;
const ThreadSetup kOneThread{"1", 1, kDefaultMinPairs};
const ThreadSetup kTwoThreads{"2", 2, kDefaultMinPairs};
const ThreadSetup kTwoThreadsAlwaysPool{"2-always-pool", 2, 0};

struct Point {
  std::string sweep;  // "objects", "classes", "threads"
  Geometry geometry = Geometry::Spread;
  int objects = 0;
  int classes = 1;
  bool skewed = false;
};

// Frames timed per variant: about a second of work by a cost model fitted on this machine
// (dense, 1 thread: 0.5 us per object plus 0.0165 us per track-detection pair of each class, plus
// 15 us a frame), at least 20 frames (the 10,000-object points), at most 3000; --quick an eighth.
int timedFrames(const std::vector<int>& counts, bool quick) {
  double pairs = 0.0, objects = 0.0;
  for (int c : counts) {
    objects += c;
    pairs += static_cast<double>(c) * c;
  }
  const double frame_us = 15.0 + 0.5 * objects + 0.0165 * pairs;
  const int frames = std::clamp(static_cast<int>(1e6 / frame_us), 20, 3000);
  return quick ? std::max(3, frames / 8) : frames;
}

std::vector<int> countsOf(const Point& p) {
  return p.skewed ? skewedCounts(p.objects, p.classes) : balancedCounts(p.objects, p.classes);
}

SceneShape shapeFor(const Point& p, int frames) {
  SceneShape shape;
  shape.classes = genericClasses(p.classes);
  shape.counts = countsOf(p);
  imageSize(p.geometry, p.objects, shape.width, shape.height);
  shape.frames = std::min(kMaxSceneFrames, kWarmupFrames + frames);
  // Deterministic, different for each point's counts, and the same for equal counts (one class
  // skewed is one class balanced).
  std::uint32_t seed = 7000 + (p.geometry == Geometry::Crowded ? 1 : 0);
  for (int c : shape.counts) seed = seed * 31 + static_cast<std::uint32_t>(c);
  shape.seed = seed;
  return shape;
}

void registerVariant(const Point& p, Association association, const ThreadSetup& threads, double motion_gate,
                     bool quick) {
  const int frames = timedFrames(countsOf(p), quick);
  const std::string name = "BM_Sweep/" + p.sweep + "/geometry:" + toString(p.geometry) +
                           "/n:" + std::to_string(p.objects) + "/classes:" + std::to_string(p.classes) +
                           "/dist:" + (p.skewed ? "skewed" : "balanced") + "/assoc:" + toString(association) +
                           "/threads:" + threads.name;
  benchmark::RegisterBenchmark(name.c_str(), [p, association, threads, motion_gate, frames](benchmark::State& state) {
    const SceneShape shape = shapeFor(p, frames);
    TrackerConfig config;
    config.classes = shape.classes;
    config.threads = threads.threads;
    config.parallel_min_pairs = threads.parallel_min_pairs;
    liftFrameLimits(config);
    const std::string why = applyAssociation(config, association, motion_gate);
    if (!why.empty()) {
      state.SkipWithError(why.c_str());
      return;
    }
    runTrackerFrames(state, config, sceneFor(shape).detections.frames, kWarmupFrames);
    state.SetLabel(std::to_string(p.objects) + " objects, " + std::to_string(p.classes) + " classes " +
                   (p.skewed ? "skewed" : "balanced") + ", " + std::to_string(static_cast<int>(shape.width)) + "x" +
                   std::to_string(static_cast<int>(shape.height)));
  })
      ->Iterations(frames)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
}

// Every variant of one point, back to back.
void registerPoint(const Point& p, const std::vector<ThreadSetup>& thread_setups, const SweepOptions& options) {
  std::vector<Association> associations = {Association::Dense, Association::Sparse};
  if (options.motion_gate > 0.0) associations.push_back(Association::SparseGated);
  for (Association a : associations) {
    for (const ThreadSetup& t : thread_setups) registerVariant(p, a, t, options.motion_gate, options.quick);
  }
}

}  // namespace

void registerSweeps(const SweepOptions& options) {
  const std::vector<int> objects = options.quick ? std::vector<int>{10, 100, 1000}
                                                 : std::vector<int>{10, 30, 100, 300, 1000, 3000, 10000};
  const std::vector<int> classes = options.quick ? std::vector<int>{1, 3, 20} : std::vector<int>{1, 2, 3, 5, 10, 20};
  const std::vector<int> speedup_objects =
      options.quick ? std::vector<int>{9, 90, 900} : std::vector<int>{3, 9, 30, 90, 300, 900, 3000};
  const int classes_objects = options.quick ? 300 : 1000;

  // Objects: 20 balanced classes (10,000 = 20 x 500, the reference), spread and crowded.
  for (Geometry g : {Geometry::Spread, Geometry::Crowded}) {
    for (int n : objects) registerPoint({"objects", g, n, 20, false}, {kOneThread, kTwoThreads}, options);
  }
  // Classes: a fixed number of objects over 1 to 20 classes, balanced and skewed.
  for (bool skewed : {false, true}) {
    for (int c : classes) {
      registerPoint({"classes", Geometry::Spread, classes_objects, c, skewed}, {kOneThread, kTwoThreads}, options);
    }
  }
  // Threads: 2 threads over 1 with 3 classes (the paper's), balanced and skewed, from the frames
  // the pool does not pay for to 3 x 1000; always-pool shows what the hand-off costs small frames.
  // Balanced also crowded: the 3 x 300 at 1242x375 (tools/bench-scale.sh threads).
  const std::vector<ThreadSetup> all_threads = {kOneThread, kTwoThreads, kTwoThreadsAlwaysPool};
  for (bool skewed : {false, true}) {
    for (int n : speedup_objects) registerPoint({"threads", Geometry::Spread, n, 3, skewed}, all_threads, options);
  }
  for (int n : speedup_objects) registerPoint({"threads", Geometry::Crowded, n, 3, false}, all_threads, options);
}

}  // namespace cort::bench
