// The whole tracker per frame on synthetic scenes with the CORT paper's class distributions
// (car, bus, motorbike counts), in every mode, and the ratios between modes measured in the same
// run. Writes Google Benchmark's JSON with --benchmark_out, and the ratio table with
// --ratios_out=FILE (default cort-bench-ratios.json).

#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cort/app/output_file.hpp"
#include "cort/app/version.hpp"
#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/tracker.hpp"

namespace cort {
namespace {

const std::vector<std::string> kClasses = {"car", "bus", "motorbike"};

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

const synth::Scene& sceneFor(std::size_t scenario) {
  static std::map<std::size_t, synth::Scene> cache;
  auto it = cache.find(scenario);
  if (it == cache.end()) {
    synth::SceneSpec spec;
    spec.objects_per_class = kScenarios[scenario].counts;
    spec.frames = 300;
    spec.width = 1920;
    spec.height = 1080;
    spec.embedding_dim = 128;  // a typical re-ID embedding
    spec.seed = 1000 + static_cast<std::uint32_t>(scenario);
    it = cache.emplace(scenario, synth::generateScene(spec, ClassNames(kClasses))).first;
  }
  return it->second;
}

void BM_TrackerFrame(benchmark::State& state) {
  const auto scenario = static_cast<std::size_t>(state.range(0));
  const ModeSetup& setup = kModes[static_cast<std::size_t>(state.range(1))];
  const auto& frames = sceneFor(scenario).detections.frames;
  TrackerConfig config;
  config.classes = kClasses;
  config.threads = setup.threads;
  config.parallel_min_pairs = setup.parallel_min_pairs;
  applyMode(config, setup.mode);

  auto tracker = std::make_unique<Tracker>(config);
  std::size_t f = 0;
  double match_us = 0.0, stage2_us = 0.0, solver_us = 0.0;
  std::int64_t detections = 0;
  for (auto _ : state) {
    if (f == frames.size()) {
      state.PauseTiming();
      tracker = std::make_unique<Tracker>(config);
      f = 0;
      state.ResumeTiming();
    }
    const FrameResult& r = tracker->step(frames[f]);
    match_us += r.match_wall_us;
    stage2_us += r.timings.stage2_us;
    solver_us += r.timings.total_us();
    detections += static_cast<std::int64_t>(frames[f].detections.size());
    benchmark::DoNotOptimize(r.tracks.data());
    ++f;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["match_us"] = match_us / n;
  state.counters["stage2_us"] = stage2_us / n;
  // Solver time summed over groups: equal across thread counts unless threads slow each other.
  state.counters["solver_sum_us"] = solver_us / n;
  state.counters["dets_per_frame"] = static_cast<double>(detections) / n;
  state.SetItemsProcessed(state.iterations());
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

// Collects the tracker runs so that main() can put the modes of each scenario side by side.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  struct Entry {
    double real_us;
    double match_us;
  };
  std::map<std::pair<int, int>, Entry> tracker;  // (scenario, mode)

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();
      if (name.rfind("BM_TrackerFrame/", 0) != 0) continue;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      int s = -1, m = -1;
      if (std::sscanf(name.c_str(), "BM_TrackerFrame/scenario:%d/mode:%d", &s, &m) != 2) continue;
      const auto counter = r.counters.find("match_us");
      tracker[{s, m}] = {r.GetAdjustedRealTime(), counter != r.counters.end() ? counter->second.value : 0.0};
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace
}  // namespace cort

int main(int argc, char** argv) {
  std::string ratios_out = "cort-bench-ratios.json";
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--ratios_out=", 13) == 0) {
      ratios_out = argv[i] + 13;
    } else if (std::strcmp(argv[i], "--version") == 0) {
      // Before Google Benchmark sees the arguments: it has its own flags and knows no --version.
      std::cout << "cort-bench " << cort::app::version() << "\n";
      return 0;
    } else if (std::strcmp(argv[i], "--help") == 0) {
      std::cout << "cort-bench: Google Benchmark suite for CORT (assignment solvers, tracker per frame).\n"
                   "  --ratios_out=FILE   write the mode ratios per scenario as JSON (default "
                   "cort-bench-ratios.json)\n"
                   "  --benchmark_filter=REGEX, --benchmark_out=FILE --benchmark_out_format=json,\n"
                   "  --benchmark_repetitions=N, --benchmark_min_time=S: see Google Benchmark.\n"
                   "  --version           print the version and exit\n"
                   "Build Release (-O3) before quoting any figure. Exit status: 0 on success, 2 on an\n"
                   "unknown option, 1 when --ratios_out cannot be written.\n";
      return 0;
    } else {
      args.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  cort::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (reporter.tracker.empty()) return 0;

  nlohmann::json out = nlohmann::json::array();
  std::printf("\n%-12s %11s %11s %11s %11s %13s %13s %13s %15s\n", "scenario", "cort-1t us", "cort-2t us",
              "pool-2t us", "mono us", "mono/cort-1t", "cort-1t/2t", "mono/cort-2t", "cort-1t/pool-2t");
  for (std::size_t s = 0; s < cort::kScenarios.size(); ++s) {
    const auto get = [&](int m) {
      const auto it = reporter.tracker.find({static_cast<int>(s), m});
      return it == reporter.tracker.end() ? 0.0 : it->second.real_us;
    };
    const double c1 = get(0), c2 = get(1), mono = get(2), iou = get(3), pool = get(4);
    if (c1 == 0.0 || mono == 0.0) continue;
    std::printf("%-12s %11.2f %11.2f %11.2f %11.2f %13.2f %13.2f %13.2f %15.2f\n", cort::kScenarios[s].name, c1,
                c2, pool, mono, mono / c1, c2 > 0 ? c1 / c2 : 0.0, c2 > 0 ? mono / c2 : 0.0,
                pool > 0 ? c1 / pool : 0.0);
    out.push_back({{"scenario", cort::kScenarios[s].name},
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
  try {
    cort::app::writeFile(ratios_out, [&](std::ostream& file) { file << out.dump(2) << "\n"; });
    std::printf("ratios written to %s\n", ratios_out.c_str());
    cort::app::flushStandardOutput();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cort-bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
