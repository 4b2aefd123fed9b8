// cort-record: subscribes to cort/tracks and writes one MOTChallenge or KITTI result file per
// stream, optionally measuring the end-to-end latency from the detections' stamp.
// The work is RecordNode's (record_node.hpp); main parses, builds, runs and prints.

#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "record_node.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-record: write the tracks published on DDS to result files.

Subscribes to cort/tracks (cort::msg::TrackFrame, RELIABLE) and writes OUT/<stream>.txt per stream
('/' and other unsafe characters in stream names become '_'), in KITTI tracking (default) or
MOTChallenge results format. The rows are the tracks cort-track would write with the tracker's
configuration: those the tracker marks reported (Track.reported, its `output` policy).

Frames are written as they arrive (DDS delivers a stream's frames in the order the tracker
published them), never held back: a gap in the frame numbers is written as a gap and counted
(the summary names the largest); a frame number that comes twice in a row is ignored with a
warning and counted. What arrived is flushed to the files before the recorder waits again, so a
SIGKILL loses only the frames still in flight.

Runs: each run of a stream goes to its own file. A TrackFrame with end_of_stream true (the
tracker ended the stream's run: its publisher sent end_of_stream, or its frame numbers went
back) closes the stream's file, flushed; the next run (a new TrackFrame.run, or frame numbers
going back) starts a new file, and so do the frames of another tracker (another cort/tracks
writer: a tracker that was restarted starts its runs and track ids again, so each tracker's
frames of a stream get their own file and ids never collide within a file). The first file of
stream S is OUT/S.txt, later ones OUT/S+2.txt, OUT/S+3.txt, ..., with S written injectively:
letters, digits, '-', '_' and '.' as they are, every other byte (and a leading '.') as %XX
("site/cam 1" -> site%2Fcam%201.txt), so two streams never share a file, none lands outside
OUT/, and '+' never appears in a stream's own file name. A stream whose file cannot be made is
not written, counted (unrecordable) and reported; the other streams keep recording. Track ids
start again in each run.

Streams: at most --max-streams files are open at once; a frame that would open one more is
refused (counted, logged with its stream and frame). A file whose stream sent nothing for
--stream-timeout seconds (its tracker went without ending the run) is closed; a later frame of
it starts a new file. Warning lines are rate-limited per kind; the counts are complete.

The recorder takes no configuration: it records the tracker's. KITTI class names come from the
tracker's cort/tracker_config (RELIABLE, TRANSIENT_LOCAL: also when the recorder starts later),
found by the fingerprint each TrackFrame carries. A frame whose configuration has not arrived
waits for it, at most 2 s and 1024 frames (then the oldest is given up) and at most 1 s at exit; frames
given up are not written, are counted (unconfigured) and get a warning. MOT rows need no class
names and never wait. -c, --set, --groups and --mode are refused (exit 2).

Stops on SIGINT/SIGTERM (exit 0, files flushed), after --count messages, once --expect-frames
frames were received, or after --idle-timeout seconds without messages (once one arrived).
--latency measures now - stamp_ns (the steady clock, as cort-replay stamps; same host only) per
message and prints p50/p99/max in microseconds at exit. --stats FILE writes the summary as JSON:
messages, frames, invalid, unconfigured, configurations, repeated, gaps, missing_frames,
largest_gap (stream, first, last: the first and last missing frame; when gaps > 0),
closed_end_of_stream, closed_restart, closed_idle, closed_exit, refused_frames, refused_streams,
dds_rejected, log_lines_held_back, tracks, per file ("streams", by file name
without .txt: S, S+2, ...) frames/rows/tracks/output/stream/run/closed/gaps/missing_frames (at
most 1024 files; files_not_listed counts the rest), arrival_fps, dropped, lost, refused (samples
that did not deserialize or fit their type, e.g. a stream longer than 80 bytes: refused before
the queue, the 1st, 2nd, 4th... on stderr), unrecordable, invalid_configurations and, with
--latency, latency_us (p50, p99, max, mean, count).

Health: every --health-period seconds (default 1; 0: none) it publishes its state, frames
written, dropped, lost and invalid input on cort/health; cort-status shows it.
Domain: --domain, else the CORT_DOMAIN_ID environment variable, else 0.
Security: --security DIR, else the CORT_SECURITY environment variable: DDS Security with that
profile (deploy/security/README.md: authenticated, access-controlled, encrypted); a missing or
bad file of it is an error naming the file (exit 1). Without either: unsecured.
Exit status: 0 on success (also --help, --version), 1 on unwritable output or a DDS failure, 2 on
bad command-line options.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-record"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  tools::RecordNodeOptions options;
  std::string format = "kitti";
  app.add_option("-o,--output", options.output, "Output folder (OUT/<stream>.txt; later runs OUT/<stream>+2.txt...)")->required();
  app.add_option("--format", format, "Result format: kitti or mot")->capture_default_str()->check(CLI::IsMember({"kitti", "mot"}));
  app::addCommonOptions(app, common, app::kDomain | app::kSecurity | app::kBusyPoll | app::kQuiet | app::kStats | app::kHealth);
  // Accepted only to say why they are refused: the configuration is the tracker's.
  std::vector<std::string> configuration;
  for (const char* name : {"-c,--config", "--set", "-g,--groups", "-m,--mode"})
    app.add_option(name, configuration)->group("")->allow_extra_args(false)->expected(1);
  app.get_option("--busy-poll")->description("Poll for tracks instead of sleeping: lower latency, one core kept busy");
  app.get_option("--quiet")->description("Only the summary line");
  app.add_option("--topic", options.topic,
                 "cort/tracks, or cort/tracks/refined (cort-tracker --fixed-lag N: each frame N frames later, refined)")
      ->capture_default_str()->check(CLI::IsMember({"cort/tracks", "cort/tracks/refined"}));
  app.add_flag("--echo", options.echo, "Print each Tracks message: stream frame ntracks total_us");
  app.add_option("--count", options.count, "Exit after N Tracks messages (0 = no limit)")->check(app::wholeNumber());
  app.add_option("--expect-frames", options.expect_frames, "Exit once N frames (over all streams) were written (0 = no limit)")
      ->check(app::wholeNumber());
  app.add_option("--idle-timeout", options.idle_timeout_s, "Exit after S seconds without messages, once one arrived (0 = never)")
      ->check(app::seconds());
  app.add_flag("--latency", options.latency, "Measure now - stamp_ns per message; print p50/p99/max (us) at exit");
  app::addStreamLimitOptions(app, options.limits, "its file is closed");

  return app::runMain(app, argc, argv, [&] {
    if (!configuration.empty())
      throw app::UsageError(
          "cort-record takes no configuration (-c, --set, --groups, --mode): it records the tracker's, "
          "published on cort/tracker_config (class names) and in every cort/tracks message (which tracks are rows); "
          "give these options to cort-tracker");
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    options.security = common.security;
    options.health_period_s = common.health_period_s;
    cort::dds::installShutdownHandlers();
    options.format = app::parseResultFormat(format);
    options.busy_poll = common.busy_poll;
    options.progress = !common.quiet;
    app::StatsFile stats(common.stats_path, "cort-record");

    tools::RecordNode node(std::move(options));
    node.run();
    const tools::RecordSummary& s = node.summary();
    tools::printSummary(s, common.quiet, stdout);
    stats.write(tools::toJson(s));
    return 0;
  });
}
