// cort-solver: solves one class group of cort-tracker's streams in its own process. The work is
// SolverNode's (solver_node.hpp); main parses, builds, runs and prints. See README.md.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/effective_config.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stale_shared_memory.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/systemd/service_notifier.hpp"
#include "solver_node.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-solver: one class group of CORT, solved in its own process.

Runs the configuration of the cort-tracker it serves, and solves its class group --group NAME:
every cort/group/<NAME>/frames message (a batch of consecutive frames of one stream: per frame
the group's detections, their frame-level indices and embeddings) is solved frame by frame by
that stream's cort::ClassSolver, and the tracks (local ids, detection indices mapped back to the
frame) of the batch are published on cort/group/<NAME>/tracks, one message per batch. A batch
that is invalid as a whole (too long, frames out of order, one bad frame) is refused, counted
(refused_batches).
The tracks are identical to those of the tracker's own local solver. Every --state-period frames of a stream
the solver publishes its tracks on cort/group/<NAME>/state (TRANSIENT_LOCAL): should the solver
die, the tracker goes on from the newest of them with the same ids, and when a solver takes the
group back the tracker sends it the group's tracks with the first frame (GroupFrame.resume).
A stream's solver is dropped when the tracker ends the stream's run (a GroupFrame with
end_of_stream), and replaced by a fresh one when a frame of another run (GroupFrame.run) comes.

Configuration. Without -c, --set, --groups and --mode (the usual way) the solver adopts the
tracker's: it waits, up to --wait-config seconds (0: no limit; Ctrl-C stops it), for the first
configuration a cort-tracker publishes on cort/tracker_config (TRANSIENT_LOCAL, so the tracker may
have started first), checks that its fingerprint is its YAML's, finds --group NAME in it (an
unknown name is an error listing the groups, exit 1) and serves. With several trackers on the
domain it serves the configuration it adopted first; a tracker with another configuration is
refused as below. Restart the solver to adopt another.
With -c/--set/--groups/--mode it builds its own configuration as cort-tracker does (without -c
the preset kitti) and serves at once. A tracker whose configuration differs is refused loudly:
one error line per configuration names both fingerprints and the first differing key, and
GroupFrames that carry another configuration's fingerprint are not solved (counted). The tracker
sees the solver's fingerprint on cort/solver_status and solves the group itself.

A cort/solver_status message announces the solver (solver_id "<host>:<pid>:<group>", the
configuration's fingerprint; active false at start, true once a tracker is matched both ways)
with AUTOMATIC liveliness (0.5 s lease), so a tracker sees it disappear. Run
cort-tracker --remote-groups NAME to use it; services/solver/README.md describes failover.

Streams: at most --max-streams streams' solvers at once; a frame of one more stream is refused
(counted, logged; the tracker gets no answer and solves that stream's group itself). A stream
without a frame for --stream-timeout seconds (a tracker that went without ending its runs) is
dropped; a later frame of the same run is refused rather than solved by a fresh solver that
would not have the run's tracks. Warning lines are rate-limited per kind; the counts are complete.

Stops on SIGINT/SIGTERM and prints "solved N frames, skipped M invalid"; --stats FILE writes
the summary as JSON (group, solver_id, config_fingerprint, config_source, solved, invalid,
refused_frames, refused_configurations, publish_failures, streams, runs_ended, runs_replaced,
expired_streams, refused_streams, refused_expired, log_lines_held_back, activated).

Security: --security DIR, else the CORT_SECURITY environment variable: DDS Security with that
profile (deploy/security/README.md: authenticated, access-controlled, encrypted); a missing or
bad file of it is an error naming the file (exit 1). Without either: unsecured.

Health: every --health-period seconds (default 1; 0: none) it publishes its state, frames
solved, dropped, lost and invalid input and the p50/p99 of its step on cort/health; cort-status
shows it (docs/operating.md, "Reading health").

Under systemd (Type=notify, $NOTIFY_SOCKET set) it sends READY=1 once it serves its group (its
configuration adopted or its own, its group topics created) and STOPPING=1 when it stops
(docs/operating.md).

Exit status: 0 on success (also --help, --version), 1 on bad configuration (an unknown
--group included), no configuration within --wait-config, or a DDS failure, 2 on bad
command-line options.)";

// cort-tracker --spawn-solvers's pid and the domain (set once, before any thread starts).
pid_t g_spawned_by = 0;
int g_domain = -1;

// At exit, after Fast DDS has let go of everything: a killed tracker leaves its shared-memory
// files behind, and keeps the ports it had open (this solver's own among them) from being
// removed; the solvers it spawned, stopped by its death (their parent-death signal), remove
// them. A live process's files are locked and stay.
void cleanUpAfterAKilledTracker() {
  if (getppid() == g_spawned_by) return;  // the tracker is alive: it stopped this solver
  const cort::dds::StaleSharedMemory removed = cort::dds::removeStaleSharedMemory("/dev/shm", g_domain);
  std::fprintf(stderr,
               "cort-solver: the tracker that started this solver (pid %d) is gone; removed %zu stale shared-memory "
               "segment(s) and %zu port(s)\n",
               static_cast<int>(g_spawned_by), removed.segments, removed.ports);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-solver"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  service::SolverNodeOptions options;
  app.add_option("--group", options.group, "The class group to solve (a name from the configuration's groups)")->required();
  double wait_config = 60.0;
  app::addCommonOptions(app, common,
                        app::kConfig | app::kSet | app::kGroups | app::kMode | app::kPrintConfig | app::kDomain | app::kSecurity |
                            app::kBusyPoll | app::kQuiet | app::kStats | app::kHealth);
  app.get_option("--config")->description(
      "YAML file or preset name; must give cort-tracker's configuration (default: adopt the tracker's; "
      "$CORT_CONFIG and the configuration directory count only with --set, -g or -m)");
  app.get_option("--groups")->description("Class groups, as cort-tracker --groups (must match the tracker's)");
  app.get_option("--print-config")->description("Print the configuration -c/--set/--groups/--mode give, and exit");
  app.add_option("--wait-config", wait_config,
                 "Without -c: longest wait for a tracker's configuration, seconds (0 = no limit)")
      ->type_name("S")->capture_default_str()->check(app::seconds());
  app.get_option("--busy-poll")->description("Poll for frames instead of sleeping: lower latency, one core kept busy");
  app.get_option("--quiet")->description("No start-up line and no summary (errors still go to stderr)");
  app::addStreamLimitOptions(app, options.limits, "its solver is dropped");
  app.add_option("--state-period", options.state_period,
                 "Publish each stream's track state every N frames (cort/group/<group>/state), so that the tracker "
                 "goes on from it, ids included, should this solver die (0 = never: a failover restarts the group)")
      ->type_name("N")->capture_default_str()->check(CLI::Range(0u, 100000u));
  pid_t spawned_by = 0;
  app.add_option("--spawned-by", spawned_by,
                 "Set by cort-tracker --spawn-solvers: its pid. SIGHUP (the tracker's death) stops the solver; if "
                 "that tracker is gone when it stops, it removes the Fast DDS shared-memory files no live process holds")
      ->type_name("PID")->check(CLI::Range(1, std::numeric_limits<int>::max()));

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    if (spawned_by > 0) {
      g_spawned_by = spawned_by;
      g_domain = options.domain;
      // Registered before Fast DDS is first used: its own static objects, which release this
      // process's ports, are destroyed before this runs.
      std::atexit(cleanUpAfterAKilledTracker);
    }
    options.security = common.security;
    options.health_period_s = common.health_period_s;
    const bool own = !common.config.empty() || !common.overrides.empty() || !common.groups.empty() || !common.mode.empty();
    if (own) {
      const app::EffectiveConfig config = app::effectiveConfig(common);
      if (common.print_config) {
        std::cout << config::toYaml(config.printable());
        return 0;
      }
      for (const auto& n : config.notes) std::cerr << "cort-solver: " << n << "\n";
      options.config = cort::dds::pipelineConfig(config.tracker(), config.modes.front());
    } else if (common.print_config) {
      throw app::UsageError("--print-config needs -c, --set, --groups or --mode: without them cort-solver adopts the "
                            "configuration a cort-tracker publishes");
    }
    options.wait_config = app::toMilliseconds(wait_config);
    options.busy_poll = common.busy_poll;
    options.progress = !common.quiet;
    app::StatsFile stats(common.stats_path, "cort-solver");
    // Type=notify units (deploy/systemd): READY=1 once it serves its group, STOPPING=1 at stop;
    // nothing without $NOTIFY_SOCKET.
    options.on_ready = [](const std::string& status) { cort::systemd::notifyReady(status); };
    options.on_stopping = [](const std::string& status) { cort::systemd::notifyStopping(status); };
    cort::dds::installShutdownHandlers();
    if (spawned_by > 0) {
      // The tracker's death reaches this process as SIGHUP (its parent-death signal), maybe twice.
      cort::dds::installHangupHandler();
      if (getppid() != spawned_by) cort::dds::requestShutdown();  // it died before the handler was there
    }

    service::SolverSummary s;
    {
      service::SolverNode node(std::move(options));
      node.run();
      s = node.summary();
    }  // the participant is gone, and this process's shared-memory files with it
    if (!common.quiet)
      std::cerr << "cort-solver: solved " << s.solved << " frames, skipped " << s.invalid << " invalid\n";
    stats.write(service::toJson(s));
    return 0;
  });
}
