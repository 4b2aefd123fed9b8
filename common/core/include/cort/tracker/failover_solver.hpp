#pragma once
// FailoverSolver: a GroupSolver that solves a group on a remote solver and, when that fails,
// locally, so that no frame is ever missing.
//
//   remote ──(submit/step throws SolverUnavailable)──▶ local (a ClassSolver, from this frame)
//      ▲                                                  │
//      └────────────(remote->ready(), before a frame)─────┘  hand-back
//
// Recovery::Off: nothing of the group's tracks carries over a switch: the new backend starts
// empty. The switch is reported through replaced() (the old backend's live tracks, as Deleted),
// and the Tracker maps the new backend's ids to fresh global ids; this class maps no ids.
//
// Recovery::On (the default): the tracks carry over both ways, ids included, and nothing is
// replaced() when they do.
//   - Failover at frame F: the local solver is restored from the newest state the remote
//     published for a frame S < F (RemoteGroupSolver::stateBefore) and steps the frames S+1..F-1
//     again, from copies of the group's detections this class keeps for the frames the remote
//     answered (at most kMaxReplayFrames; frames up to the newest state held are let go). Since
//     the remote is a ClassSolver of the same configuration and the frames are the same, the
//     local solver is then exactly where the remote was after F-1. Without a usable state (none
//     arrived, it is malformed, or it is older than the frames kept) the group starts empty as
//     with Recovery::Off, and the observer is told why (or that nothing was lost: the remote had
//     no live track, e.g. a group of a class that has not been seen yet).
//   - Hand-back at frame H: the remote is sent the local solver's state after H-1
//     (RemoteGroupSolver::resumeFrom) with frame H, and that state is also the base of a later
//     failover until the remote publishes a newer one. Frame H and the frames submitted after it
//     are therefore sent when H is stepped (the local solver has stepped H-1 then), not when
//     submitted: a hand-back costs the pipeline one frame's round trip, once.
//
// Each switch and each remotely solved frame is told to the FailoverObserver (the tracker
// service logs and counts).
//
// What counts as "ready" (e.g. only a newly matched remote solver, once discovery settled) is
// the transport's policy (RemoteGroupSolver::ready()).
//
// Pipelining: frames submitted ahead of their steps (GroupSolver::submit) are each given to a
// backend when submitted (the remote, or the local one after a failure or before a hand-back),
// and the switch itself happens when that frame is stepped, in frame order. When the remote
// fails at a step with later frames in flight, those frames are solved locally in order as they
// are stepped (their arguments are the Tracker's), so no frame is missing and the remote never
// sees a frame twice.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/group_snapshot.hpp"
#include "cort/tracker/group_solver.hpp"
#include "cort/tracker/remote_group_solver.hpp"

namespace cort {

// Told about one FailoverSolver's switches. Its solver may be stepped on any worker thread, and
// several solvers' observers at once: an observer that shares state with others must lock.
class FailoverObserver {
 public:
  virtual ~FailoverObserver() = default;
  // The remote solver could not solve `frame` (`reason`): it is solved locally from this frame on.
  virtual void onFailover(std::int64_t frame, const std::string& reason) = 0;
  // Called just before onFailover when the remote failed at `frame` with `later` frames after it
  // in flight (pipelining): they are solved locally too, in order.
  virtual void onFailoverInFlight(std::int64_t /*frame*/, std::size_t /*later*/) {}
  // A remote solver took the group back from `frame` on.
  virtual void onHandBack(std::int64_t frame) = 0;
  // The remote solver answered `frame`.
  virtual void onRemoteFrame(std::int64_t /*frame*/) {}
  // Recovery::On, at a failover at `frame` (after onFailover): the local solver goes on from the
  // remote's state after `state_frame`, with `replayed` frames stepped again; its tracks and ids
  // continue.
  virtual void onStateRecovered(std::int64_t /*frame*/, std::int64_t /*state_frame*/, std::size_t /*replayed*/) {}
  // Recovery::On, at a failover at `frame` (after onFailover): no usable state (`reason`), the
  // group starts empty with new ids.
  virtual void onStateLost(std::int64_t /*frame*/, const std::string& /*reason*/) {}
  // Recovery::On, at a failover at `frame` (after onFailover): no usable state, but the remote
  // had no live track either: the group starts empty and loses nothing.
  virtual void onNothingToRecover(std::int64_t /*frame*/) {}
  // Recovery::On, at a hand-back at `frame` (after onHandBack): the remote goes on from the local
  // solver's state (true), or its transport cannot carry a state and it starts empty (false).
  virtual void onStateHandedBack(std::int64_t /*frame*/, bool /*carried*/) {}
};

// Whether a FailoverSolver carries the group's tracks over its switches (see above).
enum class Recovery { Off, On };

class FailoverSolver final : public GroupSolver {
 public:
  // Makes the local solver a failover starts with (Tracker::makeLocalSolver).
  using LocalFactory = std::function<std::unique_ptr<ClassSolver>()>;

  // Starts on the remote solver. `observer` may be null. Throws std::invalid_argument for a
  // null remote or an empty factory.
  FailoverSolver(std::unique_ptr<RemoteGroupSolver> remote, LocalFactory make_local,
                 std::unique_ptr<FailoverObserver> observer = nullptr, Recovery recovery = Recovery::On);

  // Gives the frame to a backend: to the remote when it has the group (a SolverUnavailable gives
  // this frame and the following ones to the local solver), or, when failed over and the remote
  // is ready, hands the group back from this frame. At most kMaxSubmitted frames ahead of their
  // steps (std::logic_error past that: the Tracker bounds its depth far below).
  void submit(const Frame& frame, const std::vector<int>& detections) override;
  // The next submitted frame (submitted now when none is): the remote's answer, or, after a
  // failure now or before, the local solver's. A frame other than the next submitted one is a
  // programming error (std::logic_error).
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override;
  // The remote's (frames it holds back were submitted to it; the local solver holds none).
  void flush() override { remote_->flush(); }
  std::size_t trackCount() const override;
  const StageTimings& timings() const override;
  const std::vector<TrackReport>* replaced() const override { return replaced_ ? &ended_ : nullptr; }

  bool remote() const { return local_ == nullptr; }  // the remote solver has the group (as of the last step)
  std::size_t inFlight() const { return submitted_.size(); }  // submitted, not yet stepped

  std::size_t replayFrames() const { return kept_.size(); }  // frames kept for a replay (Recovery::On)

  static constexpr std::size_t kMaxSubmitted = 1024;
  // Frames kept for a replay, at most: a remote that publishes its state less often than this
  // (or not at all) leaves failovers without a usable state, never memory without bound.
  static constexpr std::size_t kMaxReplayFrames = 256;

 private:
  // One submitted frame: which backend solves it and what happens when it is stepped.
  struct Submitted {
    std::int64_t frame = 0;
    bool remote = false;      // the remote solves it (else the local one)
    bool hand_back = false;   // the remote takes the group back from this frame
    std::string failure;      // not empty: the remote's submit failed; the failover is at this frame
    // Recovery::On, at or after a hand-back not yet stepped: given to the remote when the
    // hand-back frame is stepped (the arguments stay valid until this frame's step returns).
    const Frame* deferred_frame = nullptr;
    const std::vector<int>* deferred_detections = nullptr;
  };

  // kept_'s oldest frame goes to spare_.
  void letGoOfOldestKept();
  GroupSolver& backend() const;
  // The current backend's live tracks end: appended to ended_ as Deleted.
  void retireBackend();
  void failover(const Frame& frame, const std::string& reason);
  // Recovery::On: the local solver restored and replayed up to the frame before `frame`, or null
  // (`why` says why not).
  std::unique_ptr<ClassSolver> recover(const Frame& frame, std::string& why);
  // Recovery::On, after the remote answered `frame`: keeps a copy of the group's detections
  // alone (what the remote was given), lets go what a state covers.
  void keep(const Frame& frame, const std::vector<int>& detections);
  // Recovery::On, the hand-back frame is stepped: the remote gets the local state and the
  // deferred frames.
  void handBackWithState(Submitted& s);

  std::unique_ptr<RemoteGroupSolver> remote_;
  LocalFactory make_local_;
  std::unique_ptr<FailoverObserver> observer_;
  Recovery recovery_;
  std::unique_ptr<ClassSolver> local_;  // set while failed over
  // What the current backend's last step returned; null when it has not stepped since it took
  // the group (it has no tracks then).
  const std::vector<TrackReport>* last_ = nullptr;
  bool replaced_ = false;             // this frame switched backend
  std::vector<TrackReport> ended_;    // this frame's ended tracks (old backend's local ids)
  std::deque<Submitted> submitted_;  // in submission (= frame) order
  bool remote_next_ = true;          // the next submitted frame goes to the remote
  bool deferring_ = false;           // a hand-back with state is submitted, not yet stepped
  // Recovery::On: the frames the remote answered since the state a failover would start from,
  // in order; and the state the remote was handed back (until it publishes a newer one).
  std::deque<Frame> kept_;
  // Kept frames let go of, reused by keep() (so at most kMaxReplayFrames + 1 frames in all).
  std::vector<Frame> spare_;
  std::optional<GroupSnapshot> handed_;
  // kept_ holds every frame the remote answered after this one (none: since the group started).
  std::optional<std::int64_t> kept_after_;
  std::vector<TrackReport> held_;  // the local solver's last reports, past a hand-back with state
};

}  // namespace cort
