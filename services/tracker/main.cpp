// cort-tracker: the real-time CORT tracker as a DDS service. Subscribes cort/detections (and
// cort/embeddings), tracks each stream with its own cort::Tracker and publishes cort/tracks.
// The work is TrackerNode's (tracker_node.hpp); main parses, builds, runs and prints.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/config_search.hpp"
#include "cort/app/effective_config.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/systemd/service_notifier.hpp"
#include "cort/tracker/tracker.hpp"
#include "solver_processes.hpp"
#include "tracker_node.hpp"
#include "tracker_summary_report.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-tracker: Class-Oriented Real-time Tracking as a DDS service.

Subscribes cort/detections (and, with --embeddings, cort/embeddings), tracks every stream (the
messages' `stream` key: one camera each) independently with its own tracker, created on the
stream's first frame, and publishes one cort/tracks message per frame: every track alive after
the frame plus those deleted in it, the per-stage timings, and the stamp_ns of the Detections
message, so subscribers can measure end-to-end latency. The tracking is exactly cort-track's.

Time: a stream's frame numbers count its frames: a jump from 9 to 20 is 10 frames predicted
across, as if they had come empty. When a DetectionFrame gives frame_rate > 0 and its stamp_ns
is later than the previous frame's, the frames elapsed are counted from the stamps instead:
max(1, round((stamp_ns - previous stamp_ns) * frame_rate / 1e9)) (for drivers that number
messages, not frames). The published TrackFrame keeps the DetectionFrame's number.

Runs: a DetectionFrame with end_of_stream true, a frame number below the stream's last one (the
publisher restarted), a step of more than --max-frame-gap frames after it (an absurd jump,
counted as frame_jumps; frames counted as in Time above), or --stream-timeout seconds without
a message of the stream (it expired) ends the stream's run: its frames still waiting for
embeddings are tracked (IoU-only if need be), one TrackFrame with end_of_stream true (run, the
last tracked frame, the stamp of the message that ended it) lists every live track as Deleted,
remote solvers are told, and the stream is forgotten (its state freed, its cort/tracks instance
unregistered). The next frame starts
TrackFrame.run + 1 with a fresh tracker: track ids start again at 1 (cort-record writes each run
to its own file). A frame number equal to the stream's last one is a duplicate: dropped and
counted (duplicate_frames).

Streams: at most --max-streams are held at once. A message of one more stream is refused: one
line naming the stream and frame, counted (refused_frames, refused_streams), while the other
streams are served; it is admitted once another stream ended or expired. The DDS input readers
hold 4 x --max-streams instances: publishers should unregister the streams they stop (DDS frees
an instance only then); samples DDS dropped because that table was full are counted
(dds_rejected) and logged.

Embeddings: with --embeddings a frame waits at most --join-wait-ms for its Embeddings message
(same stream and frame); a frame whose embeddings are late or missing is tracked IoU-only
(stage 2 skipped, TrackFrame.iou_only true) and counted. A stream's embeddings come in frame
order, so a frame goes at once (skipped) when a later frame has been joined first or its
Embeddings message has dimension 0 (none). While a stream has 64 frames waiting and its
embeddings still come, no detections are taken (back-pressure on a publisher that outruns its
re-ID: every stream waits); a stream whose embeddings stopped for --join-wait-ms holds nobody
back, and its oldest frames go IoU-only (overflow). Without --embeddings every frame is tracked
IoU-only as soon as it arrives.

Lazy re-ID (--embeddings with the configuration's reid.mode: lazy, e.g. --set reid.mode=lazy):
per frame the tracker runs stage 1, publishes an EmbeddingRequest on cort/embedding_requests
for the detections stage 1 left unmatched (all of them on frames that are multiples of
reid.refresh_period; none sent when none is needed) and waits at most --reid-wait-ms for
cort-reid --mode lazy's answer on cort/embeddings, then finishes the frame. Frames are then
stepped one at a time, so each frame blocks the tracker for at most --reid-wait-ms. A frame
whose answer does not come in time, or does not list exactly the asked-for detections, runs
stage 2 without embeddings (TrackFrame.iou_only true), counted (reid_timeouts, reid_mismatched).
docs/dds-interface.md has the protocol.

Invalid input (a NaN or negative-size box, a non-finite score, an unknown class id, embeddings
of the wrong size...) is reported on stderr with its topic, stream, frame and field, counted,
and skipped; the service keeps running. Such lines are rate-limited per kind (20 at once, then
one a second; the next printed line says how many were held back): the counts are complete.

The configuration travels with the data: at start the tracker publishes it on
cort/tracker_config (RELIABLE, TRANSIENT_LOCAL: the YAML with `threads` and
`parallel_min_pairs` at their defaults, since they never change a track, its fingerprint, the
class names, the groups and the output policy), and every cort/tracks message carries the
fingerprint and marks the tracks a result file keeps (Track.reported), so cort-record and other
subscribers need no configuration of their own. A DetectionFrame whose class_names (the
publisher's class table; empty = the tracker's) differ from the configured classes is
rejected: one error per stream naming both tables, then counted (invalid_frames,
class_table_mismatches). cort-replay publishes its table: replay MOT input to a tracker run
with -c mot.

Configuration: --config takes a YAML file or a preset name (without it $CORT_CONFIG, then the
configuration directory's tracker.yaml, else the preset kitti: docs/operating.md);
--set, --groups, --threads and --mode apply on top, as in cort-track; deploy/config/README.md
documents every key. --print-config prints the result and exits. The offline refinement (the `offline.*` keys:
backfilling, interpolation, min_track_hits) needs whole sequences and does NOT apply to this
real-time service; it is ignored here.

At start one cort/solver_status message per class group announces its solver (solver_id
"<host>:<pid>:<group>", active): every group is solved by worker threads in this process,
except the groups of --remote-groups, which cort-solver processes solve and announce.

Remote groups (--remote-groups all|NAME,NAME): each frame's detections of such a group go to its
cort-solver (cort/group/<NAME>/frames) and the tracks come back on cort/group/<NAME>/tracks;
the result is identical to solving locally. At start the tracker waits up to --wait-solvers
seconds for each remote group's solver. Failover: when a solver does not answer within
--solver-timeout-ms or loses liveliness, the frame (and the following ones) are solved by a
local solver, so no frame is missing. State recovery (the default): each cort-solver publishes
its tracks every --state-period frames (cort/group/<NAME>/state); the local solver goes on from
the newest of them, stepping the frames since again, so the group's tracks and ids continue as
if nothing had happened; a solver that comes back is sent the group's tracks with its first
frame and goes on with them. Without a usable state (none arrived, refused, too old) the group's
tracks restart empty (new ids), with a "state lost" line saying why. --no-state-recovery: every
switch restarts the group empty. --stats: state_recoveries, state_losses, refused_states.
--pipeline-depth N (default 16; 1: one round trip per frame, as before) frames
of a stream are in flight to the solvers at once, so a solver works on the next frames while
an answer travels; the frames that queue meanwhile go to a solver as one batch (one message per
group: at full speed about N/2 frames, at 10 Hz one); the
tracks are the same at any depth, and the frames in flight when a solver fails are solved here,
in order. Answers for no frame in flight, duplicates and out-of-order ones are refused and
counted (refused_answers). Each
failover prints a line on stderr (services/solver/README.md). A solver that announces another
configuration's fingerprint (cort-solver run with a different -c or --set) is never used: one
error line names it and both fingerprints, and its group is solved here. Start cort-solver
without -c to adopt this tracker's configuration.

Spawned solvers (--spawn-solvers, with --remote-groups): the tracker starts one cort-solver per
remote group itself (--solver-program, default the cort-solver beside cort-tracker, else on
PATH), on its domain, with --solver-security's profile when the tracker is secured, and with
its configuration (the solvers adopt it),
each pinned to a core of --solver-cores when given. One that dies is restarted (after 0.5 s,
doubling up to 30 s while it keeps dying within 10 s of its start); meanwhile its group fails over
here and is handed back once the new process announces itself, as above. At exit the tracker
stops them (SIGTERM; SIGKILL after 3 s). Should the tracker itself be killed, the kernel sends
each solver SIGHUP (their parent-death signal), and they stop and remove the shared-memory files the
killed tracker left in /dev/shm: no process and no file outlives it. --stats has
solver_restarts.

Fixed-lag refined output (--fixed-lag N): a second topic, cort/tracks/refined (TrackFrame, the
same QoS), carries each frame's tracks N frames after it, refined with what the N frames after it
say: the offline.* keys (backfill of tentative frames, interpolation of gaps, dropping short
tracks) applied within the lag (cort/offline/fixed_lag_refiner.hpp); every track in it is an
output row. N = 0 gives the online rows, and as N grows the rows become the offline ones
(docs/results.md, "Fixed-lag refined output"). A run's last N frames are refined and published
when the run ends, then an end_of_stream message; at a stop (--frames, a signal, --idle-timeout)
each stream's last N frames are published too, refined with what came, and no run ends.
cort-track --fixed-lag N writes the same rows (for the input up to the stop); cort-record --topic
cort/tracks/refined records them.

Start-up order: remote solvers (--wait-solvers), then --wait-subscribers cort/tracks readers
(e.g. the recorder), and only then the input readers. A cort-replay that waits for its
subscribers therefore starts once the whole chain listens, and no frame's tracks are lost.
Under systemd (Type=notify, $NOTIFY_SOCKET set) the tracker then sends READY=1, its STATUS
naming the remote groups matched and those solved here, and STOPPING=1 when it stops
(docs/operating.md).

Slow track readers: by default a reader that falls 1024 frames behind loses the oldest (the
tracker never waits for a subscriber). With --lossless publishing waits for the slowest RELIABLE
reader; with cort-replay --max-speed the whole chain then runs at the pace of its slowest part
and loses nothing (what recording a dataset through the service needs).

Health: every --health-period seconds (default 1; 0: none) it publishes its state, frames
tracked, dropped, lost and invalid input and the p50/p99 of Tracker::step on cort/health, and
STOPPING at exit; cort-status shows it (docs/operating.md, "Reading health").

--busy-poll: the main thread polls its input (yielding the core between polls) instead of
sleeping until a message arrives. It saves a thread wake-up per frame (about 0.3 ms at p50 at
10 Hz on an idle 2-core VM) and keeps a core busy; for a dedicated core and low rates.

Stops on SIGINT/SIGTERM, after --frames frames or --idle-timeout seconds without input, waits
for the tracks subscribers to acknowledge what was published, and prints: frames, streams,
runs and the runs ended (by end_of_stream, a restart, a jump, expiry), tracks, IoU-only frames
(late, overflow, skipped), invalid frames (class_table_mismatches among them), refused and duplicate frames,
dropped and lost input, refused samples (input that did not deserialize or fit its type, e.g. a
stream name longer than 80 bytes: each one also counted, the 1st, 2nd, 4th... on stderr), and the
mean and p99 Tracker::step time (and the remote groups' frames, failovers, hand-backs and invalid
solver announcements). --stats FILE writes every figure of the summary as JSON.

Security: --security DIR, else the CORT_SECURITY environment variable: DDS Security with that
profile (deploy/security/README.md: authenticated, access-controlled, encrypted); a missing or
bad file of it is an error naming the file (exit 1). Without either: unsecured.

Exit status: 0 on success (also --help, --version), 1 on bad configuration or DDS failure,
2 on bad command-line options.)";

// The start-up line: what this tracker runs.
void describe(const service::TrackerNode& node, const app::EffectiveConfig& effective,
              const service::TrackerNodeOptions& options, const std::string& reliability) {
  const TrackerConfig& config = options.config;
  const bool embeddings = options.expect_embeddings;
  const auto join_wait_ms = std::chrono::duration_cast<std::chrono::milliseconds>(options.join_wait).count();
  std::cerr << "cort-tracker: domain " << node.domainId()
            << (node.securityProfile().empty() ? "" : " (secured: " + node.securityProfile() + ")") << ", "
            << effective.source
            << (effective.default_config ? " (no --config)"
                : effective.origin != "-c" ? " (from " + effective.origin + ")" : std::string())
            << ", mode " << toString(effective.modes.front())
            << ", groups " << makeClassGroups(config, ClassNames(config.classes)).describe() << ", threads "
            << node.threads() << " (one pool for every stream), up to " << options.limits.max_streams << " streams"
            << (options.limits.expires() ? " (idle " + app::formatSeconds(options.limits.idle_timeout_s) + " s: expired)"
                                         : std::string(" (never expired)"))
            << ", "
            << (!embeddings ? std::string("IoU-only (no --embeddings)")
                : config.reid.mode == ReidMode::Lazy
                    ? "lazy re-ID (wait " +
                          std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(options.reid_wait).count()) +
                          " ms, " +
                          (config.reid.refresh_period > 0
                               ? "refresh every " + std::to_string(config.reid.refresh_period) + " frames)"
                               : std::string("no refresh)"))
                    : "embeddings (join wait " + std::to_string(join_wait_ms) + " ms)")
            << ", " << reliability << ", configuration " << config::formatFingerprint(node.configFingerprint())
            << " on " << cort::dds::topic::kTrackerConfig << "\n";
  if (!node.remoteGroups().empty()) {
    std::string names;
    for (const auto& n : node.remoteGroups()) names += (names.empty() ? "" : ",") + n;
    std::cerr << "cort-tracker: remote groups " << names << " (solver timeout " << options.solver_timeout.count()
              << " ms, pipeline depth " << options.pipeline_depth << ")\n";
  }
  if (config.offline.enabled() && !options.fixed_lag)
    std::cerr << "cort-tracker: note: offline.* refinement does not apply to the real-time service; ignored "
                 "(--fixed-lag N publishes it with N frames of delay on cort/tracks/refined)\n";
  if (embeddings && !config.stage2.enabled)
    std::cerr << "cort-tracker: note: stage2 is disabled; embeddings are joined but unused\n";
}

// cort-tracker's own options: those that fill TrackerNodeOptions directly, and those kept here
// in command-line units (milliseconds, seconds, names) until apply().
struct TrackerCli {
  std::string reliability = "reliable", remote_groups, solver_cores, solver_program, solver_security;
  bool spawn_solvers = false;
  int join_wait_ms = 20, solver_timeout_ms = 500, reid_wait_ms = 50;
  std::int64_t max_frame_gap = 1000;
  double wait_solvers = 10.0, wait_timeout = 10.0;

  void add(CLI::App& app, service::TrackerNodeOptions& options) {
    app.get_option("--threads")->description("Worker threads, one pool shared by every stream; 0 = one per core (default: config `threads`)");
    app.get_option("--config")->description("YAML file or preset name" + app::searchOrderHelp(app::trackerConfigKind()) +
                                            "; else kitti");
    app.get_option("--quiet")->description("No start-up line and no summary (errors still go to stderr)");
    app.add_flag("-e,--embeddings", options.expect_embeddings, "Subscribe cort/embeddings and join them with the detections");
    app.add_option("--join-wait-ms", join_wait_ms, "Longest wait for a frame's embeddings before tracking it IoU-only")
        ->capture_default_str()->check(CLI::Range(0, 60000));
    app.add_option("--reid-wait-ms", reid_wait_ms,
                   "Lazy re-ID (reid.mode: lazy): longest wait for cort-reid's answer before a frame's stage 2 runs without embeddings")
        ->capture_default_str()->check(CLI::Range(0, 60000));
    app.add_option("--reliability", reliability, "QoS of cort/detections and cort/embeddings: reliable or best-effort")
        ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
    app.add_option("--frames", options.max_frames, "Exit after N frames tracked (tests, benchmarks); 0 = run until stopped")
        ->capture_default_str()->check(app::wholeNumber());
    app.add_option("--idle-timeout", options.idle_timeout_s, "Exit S seconds after the last input, once some came; 0 = never")
        ->type_name("S")->capture_default_str()->check(app::seconds());
    app.add_option("--remote-groups", remote_groups,
                   "Class groups solved by cort-solver processes: all or NAME,NAME (default: none, all local)");
    auto* spawn = app.add_flag("--spawn-solvers", spawn_solvers,
                               "Start one cort-solver process per --remote-groups group, restart one that dies, stop "
                               "them at exit");
    app.add_option("--solver-cores", solver_cores,
                   "With --spawn-solvers: pin the k-th group's solver to the k-th core of LIST (cycling), e.g. 1 or 0,1")
        ->type_name("LIST")->needs(spawn);
    app.add_option("--solver-program", solver_program,
                   "With --spawn-solvers: the cort-solver to run (default: the one beside cort-tracker, else on PATH)")
        ->type_name("PATH")->needs(spawn);
    app.add_option("--solver-security", solver_security,
                   "With --spawn-solvers and DDS Security: the solvers' own profile (make-security.sh's solver role)")
        ->type_name("DIR")->needs(spawn);
    app.add_option("--solver-timeout-ms", solver_timeout_ms, "Longest wait for a remote solver's answer before failover")
        ->capture_default_str()->check(CLI::Range(1, 600000));
    app.add_option("--fixed-lag", options.fixed_lag,
                   "Also publish cort/tracks/refined: each frame's tracks N frames later, refined with the N frames "
                   "after it (the offline.* refinement within the lag; cort-track --fixed-lag N writes the same)")
        ->type_name("N")->check(CLI::Range(0, 100000));
    app.add_flag("--state-recovery,!--no-state-recovery", options.state_recovery,
                 "Remote groups: a failover goes on from the solver's published state, and a hand-back gives the "
                 "solver the group's tracks, so ids continue (default: on)");
    app.add_option("--pipeline-depth", options.pipeline_depth,
                   "Remote groups: frames of a stream in flight to the solvers at once (1 = one round trip per frame); "
                   "the tracks are the same at any depth")
        ->type_name("N")->capture_default_str()->check(CLI::Range(std::size_t{1}, cort::Tracker::kMaxInFlight));
    app.add_option("--wait-solvers", wait_solvers, "Start-up wait for every remote group's solver, seconds")
        ->type_name("S")->capture_default_str()->check(app::seconds());
    app.add_option("--wait-subscribers", options.wait_subscribers,
                   "Subscribe to the input only once N cort/tracks readers are matched (0 = at once)")
        ->capture_default_str()->check(CLI::Range(0, 1000));
    app.add_option("--wait-timeout", wait_timeout, "Longest --wait-subscribers wait, seconds; then start anyway")
        ->type_name("S")->capture_default_str()->check(app::seconds());
    app.add_flag("--lossless", options.lossless,
                 "cort/tracks waits for the slowest reader instead of letting it lose frames (recording a replay)");
    app::addStreamLimitOptions(app, options.limits, "its run ends as with end_of_stream and its state is freed");
    app.add_option("--max-frame-gap", max_frame_gap,
                   "A step of more than N frames after the stream's last (frame numbers, or stamps with a frame rate) "
                   "is an absurd jump: counted, treated as a restart")
        ->type_name("N")->capture_default_str()->check(CLI::Range(std::int64_t{1}, std::int64_t{2147483647}));
  }

  void apply(service::TrackerNodeOptions& options) const {
    options.join_wait = std::chrono::milliseconds(join_wait_ms);
    options.reid_wait = std::chrono::milliseconds(reid_wait_ms);
    options.reliability =
        reliability == "best-effort" ? cort::dds::Reliability::BestEffort : cort::dds::Reliability::Reliable;
    options.remote_groups = app::splitList(remote_groups);
    options.solver_timeout = std::chrono::milliseconds(solver_timeout_ms);
    options.wait_solvers = app::toMilliseconds(wait_solvers);
    options.wait_subscribers_timeout = app::toMilliseconds(wait_timeout);
    options.max_frame_gap = max_frame_gap;
    if (spawn_solvers && options.remote_groups.empty())
      throw app::UsageError("--spawn-solvers needs --remote-groups (the groups whose solvers it starts)");
  }

  // --spawn-solvers: the processes for the node's remote groups, on its domain and security.
  service::SolverProcessOptions solverProcesses(const service::TrackerNode& node) const {
    service::SolverProcessOptions p;
    p.program = solver_program.empty() ? besideThisProgram("cort-solver") : solver_program;
    p.groups = node.remoteGroups();
    for (const std::string& core : app::splitList(solver_cores)) {
      try {
        std::size_t used = 0;
        p.cores.push_back(std::stoi(core, &used));
        if (used != core.size()) throw std::invalid_argument(core);
      } catch (const std::exception&) {
        throw app::UsageError("--solver-cores: '" + core + "' is not a core number (LIST: e.g. 1 or 0,1)");
      }
    }
    p.domain = node.domainId();
    // A solver authenticates as a solver, not with the tracker's identity and permissions.
    if (!node.securityProfile().empty() && solver_security.empty())
      throw app::UsageError("--spawn-solvers with DDS Security needs --solver-security DIR (the solver role's profile)");
    p.security = solver_security;
    return p;
  }

  // `name` in this executable's directory when it is there (an installed tree), else `name`
  // alone, looked up on PATH.
  static std::string besideThisProgram(const std::string& name) {
    std::error_code error;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error) {
      const std::filesystem::path beside = self.parent_path() / name;
      if (std::filesystem::exists(beside, error)) return beside.string();
    }
    return name;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-tracker"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  service::TrackerNodeOptions options;
  TrackerCli cli;
  app::addCommonOptions(app, common, app::kTrackerConfig | app::kDomain | app::kSecurity | app::kBusyPoll | app::kQuiet | app::kStats | app::kHealth);
  cli.add(app, options);

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    options.security = common.security;
    options.health_period_s = common.health_period_s;
    const app::EffectiveConfig config = app::effectiveConfig(common);
    if (common.print_config) {
      std::cout << config::toYaml(config.printable());
      return 0;
    }
    for (const auto& n : config.notes) std::cerr << "cort-tracker: " << n << "\n";
    options.config = config.tracker();
    options.mode = config.modes.front();
    options.wait_mode = common.busy_poll ? cort::dds::WaitMode::Spin : cort::dds::WaitMode::Block;
    cli.apply(options);
    app::StatsFile stats(common.stats_path, "cort-tracker");

    // Type=notify units (deploy/systemd): READY=1 once started up, STOPPING=1 at stop; nothing
    // without $NOTIFY_SOCKET.
    options.on_ready = [](const std::string& status) { cort::systemd::notifyReady(status); };
    options.on_stopping = [](const std::string& status) { cort::systemd::notifyStopping(status); };
    cort::dds::installShutdownHandlers();
    service::TrackerNode node(options);
    if (!common.quiet) describe(node, config, options, cli.reliability);
    std::unique_ptr<service::SolverProcesses> spawned;
    if (cli.spawn_solvers)
      spawned = std::make_unique<service::SolverProcesses>(cli.solverProcesses(node), std::cerr);
    node.run();
    if (spawned) spawned->stop();
    const service::TrackerNodeSummary s = node.summary();
    if (!common.quiet) service::printSummary(s, !options.remote_groups.empty(), stdout);
    nlohmann::json j = service::toJson(s);
    if (spawned) {
      j["solver_restarts"] = spawned->restarts();
      if (!common.quiet) std::printf("spawned solvers restarted %llu time(s)\n", static_cast<unsigned long long>(spawned->restarts()));
    }
    stats.write(j);
    return 0;
  });
}
