#pragma once
// The CORT paper's scenarios (Table I's class distributions of car, bus and motorbike, then
// denser ones): the tracker per frame in every mode (BM_TrackerFrame), each class's own
// sub-problem as the paper's table times it (BM_PaperClasses), and the ratios between modes
// measured in the same run.

#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cort::bench {

// Collects the BM_TrackerFrame runs so that main() can put the modes of each scenario side by
// side, and passes every run on to the console.
class PaperRatioReporter : public benchmark::ConsoleReporter {
 public:
  explicit PaperRatioReporter(OutputOptions options) : ConsoleReporter(options) {}
  void ReportRuns(const std::vector<Run>& runs) override;
  bool empty() const { return real_us_.empty(); }
  // Prints the ratio table and writes it to `path` as JSON; throws when the file cannot be written.
  void writeRatios(const std::string& path) const;

 private:
  std::map<std::pair<int, int>, double> real_us_;  // (scenario, mode) -> mean frame time
};

}  // namespace cort::bench
