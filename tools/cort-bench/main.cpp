// cort-bench: the Google Benchmark suite (assignment solvers, the paper's scenarios, the scale
// sweeps). Its own options are taken out before Google Benchmark sees the arguments: Google
// Benchmark has flags of its own and knows no --version.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "cort/app/version.hpp"
#include "paper_bench.hpp"
#include "sweep_bench.hpp"

namespace {

const char* kHelp =
    "cort-bench: Google Benchmark suite for CORT: assignment solvers (BM_Square, BM_Wide), the paper's\n"
    "scenarios (BM_TrackerFrame in every mode, BM_PaperClasses per class), and the scale sweeps\n"
    "(BM_Sweep/objects, /classes, /threads: 10 to 10,000 objects, 1 to 20 classes balanced and\n"
    "skewed, dense and sparse association, 1 and 2 threads). Tracker benchmarks report, per frame,\n"
    "each stage's mean and standard deviation as counters (docs/benchmarks.md).\n"
    "  --quick             fewer sweep points and frames (checks the chain in about a minute)\n"
    "  --motion_gate=G     also run the sparse sweeps with stage2.motion_gate G (> 0)\n"
    "  --ratios_out=FILE   write the paper scenarios' mode ratios as JSON (default\n"
    "                      cort-bench-ratios.json; written when BM_TrackerFrame ran)\n"
    "  --benchmark_filter=REGEX, --benchmark_out=FILE --benchmark_out_format=json,\n"
    "  --benchmark_repetitions=N, --benchmark_min_time=S: see Google Benchmark (--help_benchmark).\n"
    "  --version           print the version and exit\n"
    "Sparse variants are skipped, saying why, when the core has no assignment.sparse key.\n"
    "tools/bench-sweeps.sh runs everything and draws the plots. Build Release (-O3) before quoting any\n"
    "figure. Exit status: 0 on success, 2 on a bad option, 1 when --ratios_out cannot be written.\n";

bool parseGate(const char* text, double& gate) {
  char* end = nullptr;
  gate = std::strtod(text, &end);
  return end != text && *end == '\0' && gate > 0.0 && gate < 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  std::string ratios_out = "cort-bench-ratios.json";
  cort::bench::SweepOptions sweeps;
  std::vector<char*> args;
  // The console reporter is ours, so Google Benchmark's --benchmark_color does not reach it:
  // colour only on a terminal, and never when asked not to.
  bool color = isatty(STDOUT_FILENO) != 0;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--benchmark_color=false") == 0) color = false;
    if (std::strncmp(argv[i], "--ratios_out=", 13) == 0) {
      ratios_out = argv[i] + 13;
    } else if (std::strcmp(argv[i], "--quick") == 0) {
      sweeps.quick = true;
    } else if (std::strncmp(argv[i], "--motion_gate=", 14) == 0) {
      if (!parseGate(argv[i] + 14, sweeps.motion_gate)) {
        std::fprintf(stderr, "cort-bench: error: --motion_gate wants a number > 0, got '%s'\n", argv[i] + 14);
        return 2;
      }
    } else if (std::strcmp(argv[i], "--version") == 0) {
      std::cout << "cort-bench " << cort::app::version() << "\n";
      return 0;
    } else if (std::strcmp(argv[i], "--help") == 0) {
      std::cout << kHelp;
      return 0;
    } else if (std::strcmp(argv[i], "--help_benchmark") == 0) {
      static char help[] = "--help";
      args.push_back(help);
    } else {
      args.push_back(argv[i]);
    }
  }
  cort::bench::registerSweeps(sweeps);
  benchmark::AddCustomContext("cort_version", cort::app::version());
  benchmark::AddCustomContext("cort_bench_quick", sweeps.quick ? "true" : "false");
  benchmark::AddCustomContext("cort_motion_gate", std::to_string(sweeps.motion_gate));

  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 2;
  cort::bench::PaperRatioReporter reporter(color ? benchmark::ConsoleReporter::OO_ColorTabular
                                                 : benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (reporter.empty()) return 0;
  try {
    reporter.writeRatios(ratios_out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cort-bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
