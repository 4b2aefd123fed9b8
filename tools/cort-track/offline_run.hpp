#pragma once
// OfflineRun: cort-track's work as a class, the shape of every CORT process (options in, run(),
// summary out): tracks each sequence in each mode, --repeat times (alternating modes, so that
// all see the same machine noise), writes one result file per sequence and mode on the first
// repeat (ResultWriter), and reports the median time per frame.

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cort/app/effective_config.hpp"
#include "cort/app/progress_bar.hpp"
#include "cort/app/result_writer.hpp"
#include "cort/app/sequence_source.hpp"
#include "cort/app/sequence_stream.hpp"

namespace cort::tools {

struct OfflineRunOptions {
  std::string input;                        // INPUT as given (for the summary)
  std::vector<app::SequenceInput> sequences;
  app::EffectiveConfig config;              // every mode of -m
  app::ResultFormat format = app::ResultFormat::Kitti;
  // -o: a file when one sequence is tracked in one mode and it has an extension, else a folder
  // (OUT/<sequence>.txt, OUT/<mode>/<sequence>.txt when several modes are compared).
  std::string output = "out/cort-track";
  int repeat = 1;
  // The offline refinement with this many frames of delay (FixedLagRefiner); none: with the
  // whole sequence (OfflineTrackBuffer).
  std::optional<std::size_t> fixed_lag;
  bool progress = true;  // the progress bar (on a terminal) and the per-sequence table on stdout
};

struct SequenceRun {
  std::string sequence, mode;
  std::uint64_t frames = 0, detections = 0;
  std::uint64_t tracks = 0;  // distinct ids written
  std::uint64_t rows = 0;
  // Embedding rows the tracker used: every row of the embeddings file in reid.mode eager, only
  // those Tracker::prepare asked for in lazy (what a re-ID service would have computed).
  std::uint64_t embeddings = 0;
  double us_per_frame = 0.0;  // median over repeats of the mean Tracker::step time
  double match_us_per_frame = 0.0;
  double max_us = 0.0;
  std::string output;
};

struct ModeTotals {
  std::string mode;
  std::uint64_t frames = 0, detections = 0, tracks = 0, rows = 0, embeddings = 0;
  double us_per_frame = 0.0;  // frame-weighted over the sequences
  double match_us_per_frame = 0.0;
  double frames_per_second = 0.0;
  double time_ratio_to_first_mode = 0.0;
};

struct OfflineRunSummary {
  std::string input;
  int threads = 0;
  int repeat = 1;
  std::vector<SequenceRun> sequences;  // sequence by sequence, modes in -m order
  std::vector<ModeTotals> modes;
  std::string output;  // the result file, or the folder (ending in '/')
  bool stopped = false;
};

class OfflineRun {
 public:
  explicit OfflineRun(OfflineRunOptions options);
  // Tracks everything; throws io::ParseError for bad input, std::runtime_error for unwritable files.
  void run();
  // From any thread: ends the run after the current frame (the files written so far stay).
  void stop() { stop_ = true; }
  const OfflineRunSummary& summary() const { return summary_; }

 private:
  struct Timing {
    double total_us = 0.0, match_us = 0.0;
  };
  // One sequence in one mode, once; writes results only when `out` is given.
  // A frame the Tracker refuses is a ParseError naming `input`'s file and the frame.
  Timing trackSequence(const TrackerConfig& config, const app::SequenceInput& input, app::SequenceStream& seq,
                       app::ResultFile* out, SequenceRun& stats, app::ProgressBar& bar, std::size_t bar_base);

  OfflineRunOptions options_;
  OfflineRunSummary summary_;
  std::atomic<bool> stop_{false};
};

// The summary's TOTAL lines (one per mode, with the time ratio to the first mode), as printed
// under the per-sequence table.
void printTotals(const OfflineRunSummary& summary, std::FILE* out);
nlohmann::json toJson(const OfflineRunSummary& summary);

}  // namespace cort::tools
