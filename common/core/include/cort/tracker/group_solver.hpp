#pragma once
// GroupSolver: what the Tracker calls to solve one class group's frames. ClassSolver is the
// in-process one; a FailoverSolver (failover_solver.hpp) puts a RemoteGroupSolver (e.g. a
// cort-solver process reached over DDS) in front of a local ClassSolver that takes over when the
// remote one fails.
//
// Track ids: a GroupSolver reports local ids, and only the Tracker hands out the global ids
// (its local -> global map). A solver that replaces its backend (a failover, a hand-back) may
// restart its local ids; it says so through replaced(), and the Tracker reports the old
// backend's tracks as Deleted and maps the new backend's ids to fresh global ids.

#include <cstddef>
#include <vector>

#include "cort/tracker/detection.hpp"
#include "cort/tracker/stage_timings.hpp"
#include "cort/tracker/track_report.hpp"

namespace cort {

class GroupSolver {
 public:
  virtual ~GroupSolver() = default;

  // Called for every active group of a frame before any group's step(), with the same arguments:
  // a solver that waits on something outside the process (a remote one sends the frame here and
  // waits for the answer in step()) starts it now, so the groups' waits overlap instead of adding
  // up. In-process solvers do nothing. step() must also work without a preceding submit().
  //
  // Pipelining (Tracker::submit / collect): several frames may be submitted before the first of
  // them is stepped, so a remote solver works on frame N+1 while frame N's answer travels. The
  // steps then come in submission order, each with the arguments of its submit(), which stay
  // valid (and unchanged) until that step() returns. A frame may be submitted to a solver that
  // turns out to have no tracks and gets no detections: stepping it changes nothing.
  virtual void submit(const Frame& /*frame*/, const std::vector<int>& /*detections*/) {}

  // The frames submitted so far may now be sent. A remote solver may hold submitted frames back
  // to send several in one message (fewer, larger messages when frames queue); the Tracker calls
  // flush() for every group before it waits for any group's answer, so that every group's
  // frames are on their way first. step() sends what it still holds itself. Never throws: a
  // failure to send shows at the step of the frames concerned. In-process solvers do nothing.
  virtual void flush() {}

  // Lazy re-ID's first half of a frame: a solver that can split its step runs everything up to
  // and including stage 1 now and returns the frame-level detection indices (ascending, a subset
  // of `detections`) whose embeddings the rest of the frame can use; the next step() with the
  // same frame continues from there. Null (the default): the solver cannot split its step (a
  // remote one), step() does the whole frame and may use every one of `detections`' embeddings.
  // Throws what step() throws for the frame, before any state changes.
  virtual const std::vector<int>* matchFirstStage(const Frame& /*frame*/, const std::vector<int>& /*detections*/) {
    return nullptr;
  }

  // Tracks one frame. `detections` are the indices (ascending) into frame.detections that belong
  // to this group. Returns a report for every track alive after the frame plus those deleted in
  // it (state Deleted), in ascending local id; a backend never reuses a local id. The reference
  // stays valid until the next submit() or step().
  virtual const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) = 0;

  virtual std::size_t trackCount() const = 0;       // live tracks (after the last step)
  virtual const StageTimings& timings() const = 0;  // of the last step

  // Null unless the last step() replaced the solver's backend before solving the frame. Then:
  // the tracks that ended with the old backend (state Deleted, the old backend's local ids,
  // ascending). step()'s reports are the new backend's, whose local ids may repeat old ones.
  virtual const std::vector<TrackReport>* replaced() const { return nullptr; }
};

}  // namespace cort
