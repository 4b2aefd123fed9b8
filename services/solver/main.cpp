// cort-solver: solves one class group of cort-tracker's streams in its own process. Subscribes
// cort/group/<group>/frames, runs one cort::ClassSolver per stream exactly as the tracker's local
// solver would, and publishes cort/group/<group>/tracks. See README.md.

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cort/tracker/class_solver.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"

namespace fs = std::filesystem;
using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-solver: one class group of CORT, solved in its own process.

Builds the tracker configuration exactly as cort-tracker does (--config, --set, --groups,
--mode), finds the class group --group NAME, and serves it: every cort/group/<NAME>/frames
message (one frame of one stream: the group's detections, their frame-level indices and
embeddings) is solved by that stream's cort::ClassSolver, and the tracks (local ids, detection
indices mapped back to the frame) are published on cort/group/<NAME>/tracks. The tracks are
identical to those of the tracker's own local solver.

A cort/solver_status message announces the solver (solver_id "<host>:<pid>:<group>"; active
false at start, true once a tracker is matched both ways) with AUTOMATIC liveliness (0.5 s
lease), so a tracker sees it disappear. Run
cort-tracker --remote-groups NAME to use it; services/solver/README.md describes failover.

Stops on SIGINT/SIGTERM. Exit status: 0 on success, 1 on bad configuration or DDS failure,
2 on bad command-line options.)";

config::CortConfig loadConfiguration(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const std::string chosen = name_or_path.empty() ? "kitti" : name_or_path;
  return config::loadConfigOrPreset(chosen, overrides);
}

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-solver"};
  app.get_formatter()->column_width(34);
  std::string group_name, config_name, groups, mode_name;
  std::vector<std::string> overrides;
  int domain = -1;
  bool quiet = false, busy_poll = false;
  app.add_option("--group", group_name, "The class group to solve (a name from the configuration's groups)")->required();
  app.add_option("-c,--config", config_name, "YAML file or preset name (default: kitti); must match cort-tracker's");
  app.add_option("--set", overrides, "Override a configuration key, e.g. --set track.out_patience=20 (repeatable)")
      ->type_name("KEY=VALUE")->allow_extra_args(false)->take_all();
  app.add_option("-g,--groups", groups, "Class groups, as cort-tracker --groups (must match the tracker's)");
  app.add_option("-m,--mode", mode_name, "cort, monolithic or iou-only (default: the configuration's `mode`)");
  app.add_option("--domain", domain, "DDS domain id, 0..232 (default: $CORT_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_flag("--busy-poll", busy_poll, "Poll for frames instead of sleeping: lower latency, one core kept busy");
  app.add_flag("-q,--quiet", quiet, "No start-up line and no summary (errors still go to stderr)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    config::CortConfig loaded = loadConfiguration(config_name, overrides);
    TrackerConfig& config = loaded.tracker;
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
    applyMode(config, mode);
    validate(config);
    const ClassNames classes(config.classes);
    const ClassGroups class_groups = makeClassGroups(config, classes);
    const ClassGroup* group = nullptr;
    std::string names;
    for (const ClassGroup& g : class_groups.groups()) {
      names += (names.empty() ? "" : ", ") + g.name;
      if (g.name == group_name) group = &g;
    }
    if (group == nullptr) throw std::invalid_argument("--group " + group_name + ": no such class group (groups: " + names + ")");

    cort::dds::installShutdownHandlers();
    cort::dds::Participant participant("cort-solver", cort::dds::resolveDomainId(domain));
    using TracksWriter = cort::dds::Writer<msg::GroupTracks, msg::GroupTracksPubSubType>;
    using StatusWriter = cort::dds::Writer<msg::SolverStatus, msg::SolverStatusPubSubType>;
    using FramesReader = cort::dds::Reader<msg::GroupFrame, msg::GroupFramePubSubType>;
    std::uint64_t solved = 0, invalid = 0;
    {
      TracksWriter tracks(participant, cort::dds::topic::groupTracks(group->name), cort::dds::groupQos());
      StatusWriter status_writer(participant, cort::dds::topic::kSolverStatus, cort::dds::solverStatusQos());
      FramesReader frames(participant, cort::dds::topic::groupFrames(group->name), cort::dds::groupQos(), 1024);
      if (busy_poll) frames.setWaitMode(cort::dds::WaitMode::Spin);

      msg::SolverStatus status;
      const std::string host = hostName();
      status.solver_id(host + ":" + std::to_string(::getpid()) + ":" + group->name);
      status.group(group->name);
      status.host(host);
      status.frames_solved(0);
      // active=false until this solver is matched both ways (a tracker's group-frames writer and
      // group-tracks reader): a tracker hands a group back to a solver only once it is active.
      status.active(false);
      if (!status_writer.write(status))
        std::cerr << "cort-solver: warning: cannot publish " << cort::dds::topic::kSolverStatus << "\n";
      if (!quiet)
        std::cerr << "cort-solver: domain " << participant.domainId() << ", group " << group->name << ", solver_id "
                  << status.solver_id() << "\n";

      std::map<std::string, std::unique_ptr<ClassSolver>> solvers;  // per stream
      std::vector<int> index, local;
      bool active = false;
      while (!cort::dds::shutdownRequested()) {
        if (!active && frames.matchedWriters() > 0 && tracks.matchedReaders() > 0) {
          active = true;
          status.active(true);
          if (!status_writer.write(status))
            std::cerr << "cort-solver: warning: cannot publish " << cort::dds::topic::kSolverStatus << "\n";
          if (!quiet) std::cerr << "cort-solver: a tracker is matched both ways; active\n";
        }
        auto message = frames.take(std::chrono::milliseconds(active ? 100 : 10));
        if (!message) continue;
        Frame frame;
        try {
          if (message->group() != group->name)
            throw std::invalid_argument(cort::dds::topic::groupFrames(group->name) + " frame " +
                                        std::to_string(message->frame()) + ": group is '" + message->group() + "'");
          frame = cort::dds::toGroupFrame(*message, &index);
        } catch (const std::invalid_argument& e) {
          if (++invalid <= 100) std::cerr << "cort-solver: skipped: " << e.what() << "\n";
          continue;
        }
        auto& solver = solvers[message->stream()];
        if (!solver) solver = std::make_unique<ClassSolver>(*group, groupConfig(config, *group));
        local.resize(frame.detections.size());
        std::iota(local.begin(), local.end(), 0);
        std::vector<TrackReport> reports = solver->step(frame, local);
        for (TrackReport& r : reports)
          if (r.detection_index >= 0) r.detection_index = index[static_cast<std::size_t>(r.detection_index)];
        if (!tracks.write(cort::dds::toGroupTracksMessage(reports, solver->timings(), message->stream(), group->name,
                                                          message->frame())))
          std::cerr << "cort-solver: warning: cannot publish tracks of frame " << message->frame() << "\n";
        ++solved;
      }
      if (tracks.matchedReaders() > 0) tracks.waitForAcknowledgments(std::chrono::seconds(2));
    }
    if (!quiet) std::cerr << "cort-solver: solved " << solved << " frames, skipped " << invalid << " invalid\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cort-solver: error: " << e.what() << "\n";
    return 1;
  }
}
