// The whole tracker per frame on synthetic scenes with the CORT paper's class distributions
// (car, bus, motorbike counts), in every mode, and each class's sub-problem alone as the paper's
// Table I reports it (stage 1 + stage 2 per class, mean and standard deviation over frames).

#include "paper_bench.hpp"

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "bench_scene.hpp"
#include "cort/app/output_file.hpp"
#include "cort/tracker/tracker.hpp"
#include "frame_statistics.hpp"
#include "tracker_run.hpp"

namespace cort::bench {
namespace {

const std::vector<std::string> kClasses = {"car", "bus", "motorbike"};
constexpr int kWarmupFrames = 5;

struct Scenario {
  const char* name;
  std::vector<int> counts;
};

// Rows of the paper's Table I, then denser scenes where the cubic cost starts to show.
const std::vector<Scenario> kScenarios = {
    {"(2,2,2)", {2, 2, 2}},    {"(3,2,1)", {3, 2, 1}},    {"(1,1,4)", {1, 1, 4}},
    {"(6,0,0)", {6, 0, 0}},    {"(0,0,6)", {0, 0, 6}},    {"(3,3,3)", {3, 3, 3}},
    {"(4,4,4)", {4, 4, 4}},    {"(10,10,10)", {10, 10, 10}}, {"(20,20,20)", {20, 20, 20}},
    {"(40,40,40)", {40, 40, 40}},
};

struct ModeSetup {
  const char* name;
  TrackerMode mode;
  int threads;
  int parallel_min_pairs;
};

const int kDefaultMinPairs = TrackerConfig{}.parallel_min_pairs;
const std::vector<ModeSetup> kModes = {
    {"cort-1thread", TrackerMode::Cort, 1, kDefaultMinPairs},
    {"cort-2threads", TrackerMode::Cort, 2, kDefaultMinPairs},  // the shipped default
    {"monolithic", TrackerMode::Monolithic, 1, kDefaultMinPairs},
    {"iou-only-1thread", TrackerMode::IouOnly, 1, kDefaultMinPairs},
    {"cort-2threads-always-pool", TrackerMode::Cort, 2, 0},  // every frame through the pool
};

SceneShape shapeOf(std::size_t scenario) {
  SceneShape shape;
  shape.classes = kClasses;
  shape.counts = kScenarios[scenario].counts;
  shape.frames = 300;
  shape.width = 1920;
  shape.height = 1080;
  shape.seed = 1000 + static_cast<std::uint32_t>(scenario);
  return shape;
}

TrackerConfig baseConfig() {
  TrackerConfig config;
  config.classes = kClasses;
  liftFrameLimits(config);
  return config;
}

void BM_TrackerFrame(benchmark::State& state) {
  const auto scenario = static_cast<std::size_t>(state.range(0));
  const ModeSetup& setup = kModes[static_cast<std::size_t>(state.range(1))];
  TrackerConfig config = baseConfig();
  config.threads = setup.threads;
  config.parallel_min_pairs = setup.parallel_min_pairs;
  applyMode(config, setup.mode);
  runTrackerFrames(state, config, sceneFor(shapeOf(scenario)).detections.frames, kWarmupFrames);
  state.SetLabel(std::string(kScenarios[scenario].name) + " " + setup.name);
}

void allScenarios(benchmark::internal::Benchmark* b) {
  b->ArgNames({"scenario", "mode"});
  for (std::size_t s = 0; s < kScenarios.size(); ++s) {
    // Modes of one scenario run back to back, so their ratio sees the same machine state.
    for (std::size_t m = 0; m < kModes.size(); ++m) b->Args({static_cast<int64_t>(s), static_cast<int64_t>(m)});
  }
}
BENCHMARK(BM_TrackerFrame)->Apply(allScenarios)->Unit(benchmark::kMicrosecond);

// Each class's solver alone, one after the other on this thread, as the paper times its
// per-class columns: one iteration steps the three classes' solvers on one frame. Counters per
// class: <class>_match_us and <class>_match_sd_us (stage 1 + stage 2), <class>_step_us (the
// solver's whole frame); max_class_match_us is the largest class's mean, the paper's "match
// time" for CORT on enough cores.
void BM_PaperClasses(benchmark::State& state) {
  const auto scenario = static_cast<std::size_t>(state.range(0));
  const TrackerConfig config = baseConfig();
  const Tracker tracker(config);  // only to make the per-class solvers as the Tracker makes them
  const auto& frames = sceneFor(shapeOf(scenario)).detections.frames;
  const std::size_t groups = tracker.groups().size();

  std::vector<std::unique_ptr<ClassSolver>> solvers(groups);
  std::vector<std::vector<int>> indices(groups);
  std::vector<RunningStatistic> match(groups), step(groups);
  std::size_t f = 0;
  const auto split = [&](const Frame& frame) {
    for (auto& i : indices) i.clear();
    for (std::size_t d = 0; d < frame.detections.size(); ++d) {
      // Default groups: one per class, in class order.
      indices[static_cast<std::size_t>(frame.detections[d].class_id)].push_back(static_cast<int>(d));
    }
  };
  const auto restart = [&] {
    for (std::size_t g = 0; g < groups; ++g) solvers[g] = tracker.makeLocalSolver(g);
    for (f = 0; f < static_cast<std::size_t>(kWarmupFrames); ++f) {
      split(frames[f]);
      for (std::size_t g = 0; g < groups; ++g) solvers[g]->step(frames[f], indices[g]);
    }
  };
  restart();
  for (auto _ : state) {
    if (f == frames.size()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    split(frames[f]);
    for (std::size_t g = 0; g < groups; ++g) {
      if (indices[g].empty() && solvers[g]->trackCount() == 0) continue;  // as the Tracker skips idle groups
      const auto& reports = solvers[g]->step(frames[f], indices[g]);
      benchmark::DoNotOptimize(reports.data());
      const StageTimings& t = solvers[g]->timings();
      match[g].add(t.stage1_us + t.stage2_us);
      step[g].add(t.total_us());
    }
    ++f;
  }
  double max_match = 0.0;
  for (std::size_t g = 0; g < groups; ++g) {
    const std::string& name = kClasses[g];
    state.counters[name + "_match_us"] = match[g].mean();
    state.counters[name + "_match_sd_us"] = match[g].sd();
    state.counters[name + "_step_us"] = step[g].mean();
    max_match = std::max(max_match, match[g].mean());
  }
  state.counters["max_class_match_us"] = max_match;
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kScenarios[scenario].name);
}
BENCHMARK(BM_PaperClasses)->DenseRange(0, static_cast<int>(kScenarios.size()) - 1)->ArgName("scenario")
    ->Unit(benchmark::kMicrosecond);

}  // namespace

void PaperRatioReporter::ReportRuns(const std::vector<Run>& runs) {
  for (const Run& r : runs) {
    const std::string name = r.benchmark_name();
    if (name.rfind("BM_TrackerFrame/", 0) != 0 || r.error_occurred) continue;
    if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
    int s = -1, m = -1;
    if (std::sscanf(name.c_str(), "BM_TrackerFrame/scenario:%d/mode:%d", &s, &m) != 2) continue;
    real_us_[{s, m}] = r.GetAdjustedRealTime();
  }
  ConsoleReporter::ReportRuns(runs);
}

void PaperRatioReporter::writeRatios(const std::string& path) const {
  nlohmann::json out = nlohmann::json::array();
  std::printf("\n%-12s %11s %11s %11s %11s %13s %13s %13s %15s\n", "scenario", "cort-1t us", "cort-2t us",
              "pool-2t us", "mono us", "mono/cort-1t", "cort-1t/2t", "mono/cort-2t", "cort-1t/pool-2t");
  for (std::size_t s = 0; s < kScenarios.size(); ++s) {
    const auto get = [&](int m) {
      const auto it = real_us_.find({static_cast<int>(s), m});
      return it == real_us_.end() ? 0.0 : it->second;
    };
    const double c1 = get(0), c2 = get(1), mono = get(2), iou = get(3), pool = get(4);
    if (c1 == 0.0 || mono == 0.0) continue;
    std::printf("%-12s %11.2f %11.2f %11.2f %11.2f %13.2f %13.2f %13.2f %15.2f\n", kScenarios[s].name, c1, c2, pool,
                mono, mono / c1, c2 > 0 ? c1 / c2 : 0.0, c2 > 0 ? mono / c2 : 0.0, pool > 0 ? c1 / pool : 0.0);
    out.push_back({{"scenario", kScenarios[s].name},
                   {"cort_1thread_us", c1},
                   {"cort_2threads_us", c2},
                   {"monolithic_us", mono},
                   {"iou_only_1thread_us", iou},
                   {"cort_2threads_always_pool_us", pool},
                   {"cort_1thread_over_2threads_always_pool", pool > 0 ? c1 / pool : 0.0},
                   {"monolithic_over_cort_1thread", mono / c1},
                   {"cort_1thread_over_2threads", c2 > 0 ? c1 / c2 : 0.0},
                   {"monolithic_over_cort_2threads", c2 > 0 ? mono / c2 : 0.0}});
  }
  app::writeFile(path, [&](std::ostream& file) { file << out.dump(2) << "\n"; });
  std::printf("ratios written to %s\n", path.c_str());
  app::flushStandardOutput();
}

}  // namespace cort::bench
