#pragma once
// SolverNode: cort-solver's process, one class group of cort-tracker's streams solved in its own
// process. Subscribes cort/group/<group>/frames, runs one cort::ClassSolver per stream exactly as
// the tracker's local solver would, and publishes cort/group/<group>/tracks. It announces itself
// on cort/solver_status (active once a tracker is matched both ways). See README.md.
//
// Runs: a GroupFrame with end_of_stream true drops the stream's ClassSolver (memory is bounded
// by the streams running), and a GroupFrame whose run differs from the stream's solver's starts
// a fresh one (its answers carry the run).
//
// run() serves until stop() (any thread) or SIGINT/SIGTERM (cort::dds::shutdownRequested()),
// then waits briefly for the tracker to acknowledge the last tracks.

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "cortPubSubTypes.h"

namespace cort::service {

struct SolverNodeOptions {
  TrackerConfig config;  // the tracker's (mode applied)
  std::string group;     // the class group to solve, by name
  int domain = -1;
  bool busy_poll = false;
  bool progress = true;  // start-up and "active" lines on the log
  std::ostream* log = nullptr;  // nullptr = std::cerr
};

struct SolverSummary {
  std::string group;
  std::string solver_id;  // "<host>:<pid>:<group>"
  int domain = 0;
  std::uint64_t solved = 0;   // frames solved and published
  std::uint64_t invalid = 0;  // frames skipped (did not convert, or another group's)
  std::uint64_t publish_failures = 0;
  std::size_t streams = 0;    // streams with a solver at the end
  std::uint64_t runs_ended = 0;    // streams dropped by an end_of_stream GroupFrame
  std::uint64_t runs_replaced = 0;  // a frame of another run replaced a stream's solver (no end_of_stream seen)
  bool activated = false;  // a tracker was matched both ways at some point
};

class SolverNode {
 public:
  // Finds the group and creates the participant, writers and reader, and announces the solver
  // (active false). Throws std::invalid_argument naming the groups when `group` is not one,
  // std::runtime_error when DDS entities cannot be created.
  explicit SolverNode(SolverNodeOptions options);
  ~SolverNode();
  SolverNode(const SolverNode&) = delete;
  SolverNode& operator=(const SolverNode&) = delete;

  void run();
  void stop() { stop_ = true; }
  const SolverSummary& summary() const { return summary_; }

 private:
  using TracksWriter = dds::Writer<msg::GroupTracks, msg::GroupTracksPubSubType>;
  using StatusWriter = dds::Writer<msg::SolverStatus, msg::SolverStatusPubSubType>;
  using FramesReader = dds::Reader<msg::GroupFrame, msg::GroupFramePubSubType>;

  bool stopping() const;
  void announce(bool active);
  void solve(const msg::GroupFrame& message);
  // The stream's solver for the message's run: a fresh one for a new stream or a new run.
  ClassSolver& solverOf(const msg::GroupFrame& message);
  // A GroupFrame with end_of_stream: forgets the stream.
  void endStream(const msg::GroupFrame& message);

  SolverNodeOptions options_;
  std::ostream& log_;
  std::atomic<bool> stop_{false};
  ClassGroup group_;
  dds::Participant participant_;
  std::unique_ptr<TracksWriter> tracks_;
  std::unique_ptr<StatusWriter> status_writer_;
  std::unique_ptr<FramesReader> frames_;
  msg::SolverStatus status_;
  struct StreamSolver {
    std::uint32_t run = 0;
    std::unique_ptr<ClassSolver> solver;
  };
  std::map<std::string, StreamSolver> solvers_;  // per stream
  std::vector<int> index_, local_;                                // reused per frame
  SolverSummary summary_;
};

nlohmann::json toJson(const SolverSummary& summary);

}  // namespace cort::service
