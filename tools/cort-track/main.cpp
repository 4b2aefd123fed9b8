// cort-track: the offline tracker. Reads detection sequences, runs the CORT core on them and
// writes MOTChallenge or KITTI result files, reporting frames, tracks and time per frame.
// The work is OfflineRun's (offline_run.hpp); main parses, builds, runs and prints.

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/config_search.hpp"
#include "cort/app/effective_config.hpp"
#include "cort/app/input_options.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "offline_run.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-track: Class-Oriented Real-time Tracking, offline.

Tracks every sequence of INPUT and writes one result file per sequence.

INPUT layouts (--format auto tells them apart):
  kitti      a KITTI tracking label_02-layout file with an 18th column, the score
             (frame id type trunc occl alpha x1 y1 x2 y2 h w l x y z ry score), or a folder of
             such <sequence>.txt files
  mot        a MOTChallenge det.txt, a sequence folder holding det/det.txt (and seqinfo.ini for
             the length), or a folder of sequence folders (those without det/ are skipped)
  pointrcnn  a root holding Pedestrian/ Car/ Cyclist/ with <sequence>.txt in each (the public
             PointRCNN KITTI detections; logit scores are mapped by 1 / (1 + exp(-logit)))

Embeddings (optional, enable stage 2): a CSV of frame,index,v0..vD-1 rows, or a folder of
<sequence>.csv files. Without them the tracker runs IoU-only.

A sequence is named after its file (0000.txt -> 0000), its MOT folder, or, for a file called
detections.txt, its folder. Each is checked whole first (a bad row is an error before anything
is written), then read frame by frame, so memory does not grow with its length; rows not
sorted by frame (and PointRCNN roots) are read whole instead, with the same results.

Output: --output FILE for one sequence, otherwise a folder of <sequence>.txt (with a
subfolder per mode when several modes are compared).

Refinement: the offline.* keys refine the tracks with the whole sequence (backfill, interpolation,
dropping short tracks). --fixed-lag N refines each frame with only the N frames after it, as a
live consumer that accepts N frames of delay gets it (cort/offline/fixed_lag_refiner.hpp).

Configuration: --config takes a YAML file or a preset name (default, kitti, mot, synthetic);
without it $CORT_CONFIG, then the configuration directory's tracker.yaml (docs/operating.md),
else the preset matching the input: mot for MOT input, else kitti (the rule every CORT tool
follows). --set, --groups, --threads and --mode apply on top, in that order;
deploy/config/README.md documents every key. --print-config prints the result and exits.

Lazy re-ID (--set reid.mode=lazy, --set reid.refresh_period=N): stage 2 and new tracks use
only the embedding rows the tracker asks for (the detections stage 1 left unmatched, and every
detection on frames that are multiples of N), as cort-tracker asks cort-reid over DDS; the
embeddings file still holds every row.

--stats FILE (or --json FILE) writes the per-sequence and per-mode figures as JSON, with the
tool and its version, including the embedding rows used (embeddings, embeddings_per_frame).

Exit status: 0 on success (also --help, --version), 1 on bad input or configuration or an
unwritable file, 2 on bad command-line options.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-track"};
  app.get_formatter()->column_width(34);
  app::InputOptions input;
  app::CommonOptions common;
  tools::OfflineRunOptions run_options;
  std::string output_format;
  app::addInputOptions(app, input);
  app::addCommonOptions(app, common, app::kTrackerConfig | app::kQuiet | app::kStats);
  app.get_option("--config")->description("YAML file or preset name" + app::searchOrderHelp(app::trackerConfigKind()) +
                                          "; else kitti, or mot for MOT input");
  app.get_option("--mode")->description("cort, monolithic or iou-only (default: the configuration's `mode`); a comma "
                                        "list (cort,monolithic) compares them side by side");
  app.get_option("--quiet")->description("No progress bar and no per-sequence lines");
  app.add_option("-o,--output", run_options.output, "Result file (one sequence) or folder")->capture_default_str();
  app.add_option("--output-format", output_format, "mot or kitti (default: mot for MOT input, else kitti)")
      ->check(CLI::IsMember({"mot", "kitti"}));
  app.add_option("-r,--repeat", run_options.repeat, "Track each sequence N times and report the median time (results written once)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--json", common.stats_path, "The same as --stats (kept for scripts)")->type_name("FILE");
  app.add_option("--fixed-lag", run_options.fixed_lag,
                 "Write each frame as a live consumer with N frames of delay would get it: the offline refinement "
                 "(offline.*) of frame t-N with what frames up to t say (FixedLagRefiner); the limit as N grows is "
                 "the offline output")
      ->type_name("N")->check(CLI::Range(0, 100000));

  return app::runMain(app, argc, argv, [&] {
    std::vector<std::string> notes;
    run_options.sequences = app::discoverInputs(input, notes);
    const app::InputFormat format = run_options.sequences.front().format;
    run_options.config = app::effectiveConfig(common, format, /*mode_list=*/true);
    if (common.print_config) {
      std::cout << config::toYaml(run_options.config.printable());
      return 0;
    }
    run_options.input = input.path;
    run_options.format = !output_format.empty() ? app::parseResultFormat(output_format)
                         : format == app::InputFormat::Mot ? app::ResultFormat::Mot : app::ResultFormat::Kitti;
    run_options.progress = !common.quiet;
    for (const auto& n : notes) std::cerr << "cort-track: " << n << "\n";
    for (const auto& n : run_options.config.notes) std::cerr << "cort-track: " << n << "\n";
    app::StatsFile stats(common.stats_path, "cort-track");

    tools::OfflineRun run(std::move(run_options));
    run.run();
    const tools::OfflineRunSummary& summary = run.summary();
    if (!common.quiet) tools::printTotals(summary, stdout);
    stats.write(tools::toJson(summary));
    if (!common.quiet) std::cerr << "cort-track: results in " << summary.output << "\n";
    return 0;
  });
}
