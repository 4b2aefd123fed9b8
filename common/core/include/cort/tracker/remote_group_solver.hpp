#pragma once
// RemoteGroupSolver: a GroupSolver whose work is done elsewhere (another process, another host)
// and can therefore fail. It is the transport only: a FailoverSolver (failover_solver.hpp) wraps
// it, solves locally while it is unavailable and hands the group back when it is ready.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "cort/tracker/group_snapshot.hpp"
#include "cort/tracker/group_solver.hpp"

namespace cort {

// A frame cannot be solved remotely: what() is the reason (no answer in time, the solver is gone,
// an invalid answer, ...), as it should appear in a log line.
class SolverUnavailable : public std::runtime_error {
 public:
  explicit SolverUnavailable(const std::string& reason) : std::runtime_error(reason) {}
};

class RemoteGroupSolver : public GroupSolver {
 public:
  // submit() and step() throw SolverUnavailable when this frame cannot be solved remotely. A
  // throw leaves the reports the last successful step() returned unchanged (they are the tracks
  // that end with the failure). After a throw the remote side's tracks count as lost: the solver
  // is used again only once ready() said so, and then solves the group from empty (its local ids
  // may restart; the Tracker maps them to fresh global ids).

  // Whether a remote solver can take the group from this frame on, asked before each frame while
  // the group is solved locally. The transport's own hand-back policy lives here (e.g. only a
  // newly matched solver, once discovery has settled).
  virtual bool ready() = 0;

  // State recovery (FailoverSolver with Recovery::On). A transport whose remote solver publishes
  // its state every few frames (cort-solver --state-period) says what it holds; the defaults
  // hold nothing, and the group then starts empty at every switch.
  //
  // The newest state the remote published after a frame before `frame` (last_frame < frame), of
  // this solver's stream and run. Throws std::invalid_argument when that state is malformed
  // (the reason names the topic and field).
  virtual std::optional<GroupSnapshot> stateBefore(std::int64_t /*frame*/) { return std::nullopt; }
  // The last_frame of the newest state held that is at most `frame`: the frames up to it need no
  // longer be kept for a replay.
  virtual std::optional<std::int64_t> stateFrameAtMost(std::int64_t /*frame*/) { return std::nullopt; }
  // The next frame submitted is to be solved from `state` (taken after the frame before it)
  // instead of from empty: a hand-back that keeps the group's tracks and ids. False: this
  // transport cannot carry it, and the remote starts empty.
  virtual bool resumeFrom(const GroupSnapshot& /*state*/) { return false; }
};

}  // namespace cort
