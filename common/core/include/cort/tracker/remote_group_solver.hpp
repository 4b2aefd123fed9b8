#pragma once
// RemoteGroupSolver: a GroupSolver whose work is done elsewhere (another process, another host)
// and can therefore fail. It is the transport only: a FailoverSolver (failover_solver.hpp) wraps
// it, solves locally while it is unavailable and hands the group back when it is ready.

#include <stdexcept>
#include <string>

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
};

}  // namespace cort
