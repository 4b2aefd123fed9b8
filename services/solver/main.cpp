// cort-solver: solves one class group of cort-tracker's streams in its own process. The work is
// SolverNode's (solver_node.hpp); main parses, builds, runs and prints. See README.md.

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/effective_config.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "solver_node.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-solver: one class group of CORT, solved in its own process.

Builds the tracker configuration exactly as cort-tracker does (--config, --set, --groups,
--mode; without --config the preset kitti), finds the class group --group NAME, and serves it: every cort/group/<NAME>/frames
message (one frame of one stream: the group's detections, their frame-level indices and
embeddings) is solved by that stream's cort::ClassSolver, and the tracks (local ids, detection
indices mapped back to the frame) are published on cort/group/<NAME>/tracks. The tracks are
identical to those of the tracker's own local solver. A stream's solver is dropped when the
tracker ends the stream's run (a GroupFrame with end_of_stream), and replaced by a fresh one
when a frame of another run (GroupFrame.run) comes.

A cort/solver_status message announces the solver (solver_id "<host>:<pid>:<group>"; active
false at start, true once a tracker is matched both ways) with AUTOMATIC liveliness (0.5 s
lease), so a tracker sees it disappear. Run
cort-tracker --remote-groups NAME to use it; services/solver/README.md describes failover.

Stops on SIGINT/SIGTERM and prints "solved N frames, skipped M invalid"; --stats FILE writes
the summary as JSON (group, solver_id, solved, invalid, publish_failures, streams, runs_ended,
runs_replaced, activated).

Exit status: 0 on success (also --help, --version), 1 on bad configuration (an unknown
--group included) or a DDS failure, 2 on bad command-line options.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-solver"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  service::SolverNodeOptions options;
  app.add_option("--group", options.group, "The class group to solve (a name from the configuration's groups)")->required();
  app::addCommonOptions(app, common,
                        app::kConfig | app::kSet | app::kGroups | app::kMode | app::kPrintConfig | app::kDomain |
                            app::kBusyPoll | app::kQuiet | app::kStats);
  app.get_option("--config")->description("YAML file or preset name (default: kitti); must match cort-tracker's");
  app.get_option("--groups")->description("Class groups, as cort-tracker --groups (must match the tracker's)");
  app.get_option("--busy-poll")->description("Poll for frames instead of sleeping: lower latency, one core kept busy");
  app.get_option("--quiet")->description("No start-up line and no summary (errors still go to stderr)");

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    const app::EffectiveConfig config = app::effectiveConfig(common);
    if (common.print_config) {
      std::cout << config::toYaml(config.printable());
      return 0;
    }
    options.config = config.tracker();
    options.busy_poll = common.busy_poll;
    options.progress = !common.quiet;
    app::StatsFile stats(common.stats_path, "cort-solver");
    cort::dds::installShutdownHandlers();

    service::SolverNode node(std::move(options));
    node.run();
    const service::SolverSummary& s = node.summary();
    if (!common.quiet)
      std::cerr << "cort-solver: solved " << s.solved << " frames, skipped " << s.invalid << " invalid\n";
    stats.write(service::toJson(s));
    return 0;
  });
}
