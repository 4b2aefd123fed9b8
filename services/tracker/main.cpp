// cort-tracker: the real-time CORT tracker as a DDS service. Subscribes cort/detections (and
// cort/embeddings), tracks each stream with its own cort::Tracker and publishes cort/tracks.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/tracker/tracker.hpp"
#include "tracker_node.hpp"

namespace fs = std::filesystem;
using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-tracker: Class-Oriented Real-time Tracking as a DDS service.

Subscribes cort/detections (and, with --embeddings, cort/embeddings), tracks every stream (the
messages' `stream` key: one camera each) independently with its own tracker, created on the
stream's first frame, and publishes one cort/tracks message per frame: every track alive after
the frame plus those deleted in it, the per-stage timings, and the stamp_ns of the Detections
message, so subscribers can measure end-to-end latency. The tracking is exactly cort-track's.

Embeddings: with --embeddings a frame waits at most --join-wait-ms for its Embeddings message
(same stream and frame); a frame whose embeddings are late or missing is tracked IoU-only
(stage 2 skipped, TrackFrame.iou_only true) and counted. Without --embeddings every frame is
tracked IoU-only as soon as it arrives.

Invalid input (a NaN or negative-size box, a non-finite score, an unknown class id, embeddings
of the wrong size...) is reported on stderr with its topic, stream, frame and field, counted,
and skipped; the service keeps running.

Configuration: --config takes a YAML file or a preset name (default: kitti);
deploy/config/README.md documents every key. The offline refinement (the `offline.*` keys:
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
fresh local solver, so no frame is missing; that group's tracks restart empty (new ids). A
solver that comes back gets the group back from the next frame, again starting empty. Each
failover prints a line on stderr (services/solver/README.md).

Start-up order: remote solvers (--wait-solvers), then --wait-subscribers cort/tracks readers
(e.g. the recorder), and only then the input readers. A cort-replay that waits for its
subscribers therefore starts once the whole chain listens, and no frame's tracks are lost.

Slow track readers: by default a reader that falls 1024 frames behind loses the oldest (the
tracker never waits for a subscriber). With --lossless publishing waits for the slowest RELIABLE
reader; with cort-replay --max-speed the whole chain then runs at the pace of its slowest part
and loses nothing (what recording a dataset through the service needs).

--busy-poll: the main thread polls its input (yielding the core between polls) instead of
sleeping until a message arrives. It saves a thread wake-up per frame (about 0.3 ms at p50 at
10 Hz on an idle 2-core VM) and keeps a core busy; for a dedicated core and low rates.

Stops on SIGINT/SIGTERM, after --frames frames or --idle-timeout seconds without input, waits
for the tracks subscribers to acknowledge what was published, and prints: frames, streams,
tracks, IoU-only (late) frames, invalid frames, dropped and lost input, and the mean and p99
Tracker::step time.

Exit status: 0 on success, 1 on bad configuration or DDS failure, 2 on bad command-line options.)";

config::CortConfig loadConfiguration(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const std::string chosen = name_or_path.empty() ? "kitti" : name_or_path;
  return config::loadConfigOrPreset(chosen, overrides);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-tracker"};
  app.get_formatter()->column_width(34);
  std::string config_name, groups, mode_name, reliability = "reliable";
  std::vector<std::string> overrides;
  int threads = -1;
  int domain = -1;
  int join_wait_ms = 20;
  std::uint64_t max_frames = 0;
  double idle_timeout = 0.0;
  bool expect_embeddings = false, quiet = false, print_config = false;
  std::string remote_groups;
  int solver_timeout_ms = 500;
  double wait_solvers = 10.0;
  int wait_subscribers = 0;
  bool lossless = false, busy_poll = false;
  double wait_subscribers_timeout = 10.0;

  app.add_option("-c,--config", config_name, "YAML file or preset name (default: kitti)");
  app.add_option("--set", overrides, "Override a configuration key, e.g. --set track.out_patience=20 (repeatable)")
      ->type_name("KEY=VALUE")->allow_extra_args(false)->take_all();
  app.add_option("-t,--threads", threads, "Worker threads per stream; 0 = one per core (default: config `threads`)");
  app.add_option("-g,--groups", groups, "Class groups: per-class, all, or e.g. 'Car+Van+Truck,Pedestrian'");
  app.add_option("-m,--mode", mode_name, "cort, monolithic or iou-only (default: the configuration's `mode`)");
  app.add_option("--domain", domain, "DDS domain id, 0..232 (default: $CORT_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_flag("-e,--embeddings", expect_embeddings, "Subscribe cort/embeddings and join them with the detections");
  app.add_option("--join-wait-ms", join_wait_ms, "Longest wait for a frame's embeddings before tracking it IoU-only")
      ->capture_default_str()->check(CLI::Range(0, 60000));
  app.add_option("--reliability", reliability, "QoS of cort/detections and cort/embeddings: reliable or best-effort")
      ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
  app.add_option("--frames", max_frames, "Exit after N frames tracked (tests, benchmarks); 0 = run until stopped")
      ->capture_default_str();
  app.add_option("--idle-timeout", idle_timeout, "Exit S seconds after the last input, once some came; 0 = never")
      ->type_name("S")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--remote-groups", remote_groups,
                 "Class groups solved by cort-solver processes: all or NAME,NAME (default: none, all local)");
  app.add_option("--solver-timeout-ms", solver_timeout_ms, "Longest wait for a remote solver's answer before failover")
      ->capture_default_str()->check(CLI::Range(1, 600000));
  app.add_option("--wait-solvers", wait_solvers, "Start-up wait for every remote group's solver, seconds")
      ->type_name("S")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--wait-subscribers", wait_subscribers,
                 "Subscribe to the input only once N cort/tracks readers are matched (0 = at once)")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  app.add_option("--wait-timeout", wait_subscribers_timeout, "Longest --wait-subscribers wait, seconds; then start anyway")
      ->type_name("S")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_flag("--lossless", lossless,
               "cort/tracks waits for the slowest reader instead of letting it lose frames (recording a replay)");
  app.add_flag("--busy-poll", busy_poll,
               "Wait for input by polling, not sleeping: lower latency at low rates, one core kept busy");
  app.add_flag("--print-config", print_config, "Print the effective configuration and exit");
  app.add_flag("-q,--quiet", quiet, "No start-up line and no summary (errors still go to stderr)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    config::CortConfig loaded = loadConfiguration(config_name, overrides);
    TrackerConfig& config = loaded.tracker;
    if (threads >= 0) config.threads = threads;
    if (!groups.empty()) {
      config.monolithic_groups = false;
      config.groups.clear();
      if (groups == "all") {
        config.monolithic_groups = true;
      } else if (groups != "per-class") {
        config.groups = ClassGroups::parseSpecs(groups);
      }
    }
    const TrackerMode mode = mode_name.empty() ? loaded.mode : parseTrackerMode(mode_name);
    if (mode == TrackerMode::Monolithic && !groups.empty() && groups != "all") {
      throw std::invalid_argument("--groups conflicts with --mode monolithic (which is one group of every class)");
    }
    loaded.mode = mode;
    applyMode(config, mode);
    validate(config);
    if (print_config) {
      std::cout << config::toYaml(loaded);
      return 0;
    }

    service::TrackerNodeOptions options;
    options.config = config;
    options.domain = cort::dds::resolveDomainId(domain);
    options.expect_embeddings = expect_embeddings;
    options.join_wait = std::chrono::milliseconds(join_wait_ms);
    options.reliability = reliability == "best-effort" ? cort::dds::Reliability::BestEffort : cort::dds::Reliability::Reliable;
    options.max_frames = max_frames;
    options.idle_timeout_s = idle_timeout;
    if (!remote_groups.empty()) {
      std::stringstream list(remote_groups);
      for (std::string name; std::getline(list, name, ',');)
        if (!name.empty()) options.remote_groups.push_back(name);
    }
    options.solver_timeout = std::chrono::milliseconds(solver_timeout_ms);
    options.wait_solvers = std::chrono::milliseconds(static_cast<long long>(wait_solvers * 1000.0));
    options.wait_subscribers = wait_subscribers;
    options.lossless = lossless;
    options.wait_mode = busy_poll ? cort::dds::WaitMode::Spin : cort::dds::WaitMode::Block;
    options.wait_subscribers_timeout =
        std::chrono::milliseconds(static_cast<long long>(wait_subscribers_timeout * 1000.0));

    cort::dds::installShutdownHandlers();
    service::TrackerNode node(options);
    if (!quiet) {
      const ClassNames classes(config.classes);
      std::cerr << "cort-tracker: domain " << node.domainId() << ", mode " << toString(mode) << ", groups "
                << makeClassGroups(config, classes).describe() << ", threads " << resolveThreadCount(config.threads)
                << " per stream, " << (expect_embeddings ? "embeddings (join wait " + std::to_string(join_wait_ms) + " ms)"
                                                         : std::string("IoU-only (no --embeddings)"))
                << ", " << reliability << "\n";
      if (!node.remoteGroups().empty()) {
        std::string names;
        for (const auto& n : node.remoteGroups()) names += (names.empty() ? "" : ",") + n;
        std::cerr << "cort-tracker: remote groups " << names << " (solver timeout " << solver_timeout_ms << " ms)\n";
      }
      if (config.offline.enabled())
        std::cerr << "cort-tracker: note: offline.* refinement does not apply to the real-time service; ignored\n";
      if (expect_embeddings && !config.stage2.enabled)
        std::cerr << "cort-tracker: note: stage2 is disabled; embeddings are joined but unused\n";
    }
    node.run();
    const service::TrackerNodeSummary s = node.summary();
    if (!quiet) {
      std::printf("frames %llu\nstreams %zu\ntracks %llu\niou_only_late %llu\niou_only_overflow %llu\n"
                  "invalid_frames %llu\n",
                  static_cast<unsigned long long>(s.frames), s.streams, static_cast<unsigned long long>(s.tracks),
                  static_cast<unsigned long long>(s.iou_only_late), static_cast<unsigned long long>(s.iou_only_overflow),
                  static_cast<unsigned long long>(s.invalid_frames));
      std::printf("invalid_embeddings %llu\nstale_embeddings %llu\ndropped %llu\nlost %llu\n",
                  static_cast<unsigned long long>(s.invalid_embeddings),
                  static_cast<unsigned long long>(s.stale_embeddings + s.mismatched_embeddings),
                  static_cast<unsigned long long>(s.dropped + s.publish_failures),
                  static_cast<unsigned long long>(s.lost));
      std::printf("step_mean_us %.2f\nstep_p99_us %.2f\n", s.step_mean_us, s.step_p99_us);
      if (!options.remote_groups.empty())
        std::printf("remote_frames %llu\nfailovers %llu\nhandbacks %llu\n",
                    static_cast<unsigned long long>(s.remote_frames), static_cast<unsigned long long>(s.failovers),
                    static_cast<unsigned long long>(s.handbacks));
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cort-tracker: error: " << e.what() << "\n";
    return 1;
  }
}
