#pragma once
// FailoverSolver: a GroupSolver that solves a group on a remote solver and, when that fails,
// locally, so that no frame is ever missing.
//
//   remote ──(submit/step throws SolverUnavailable)──▶ local (a fresh ClassSolver, from this frame)
//      ▲                                                  │
//      └────────────(remote->ready(), before a frame)─────┘  hand-back, the remote starts empty
//
// Nothing of the group's tracks carries over a switch: the new backend starts empty. The switch
// is reported through replaced() (the old backend's live tracks, as Deleted), and the Tracker
// maps the new backend's ids to fresh global ids; this class maps no ids. Each switch and each
// remotely solved frame is told to the FailoverObserver (the tracker service logs and counts).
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
#include <string>
#include <vector>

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
};

class FailoverSolver final : public GroupSolver {
 public:
  // Makes the local solver a failover starts with (Tracker::makeLocalSolver).
  using LocalFactory = std::function<std::unique_ptr<GroupSolver>()>;

  // Starts on the remote solver. `observer` may be null. Throws std::invalid_argument for a
  // null remote or an empty factory.
  FailoverSolver(std::unique_ptr<RemoteGroupSolver> remote, LocalFactory make_local,
                 std::unique_ptr<FailoverObserver> observer = nullptr);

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

  static constexpr std::size_t kMaxSubmitted = 1024;

 private:
  // One submitted frame: which backend solves it and what happens when it is stepped.
  struct Submitted {
    std::int64_t frame = 0;
    bool remote = false;      // the remote solves it (else the local one)
    bool hand_back = false;   // the remote takes the group back from this frame
    std::string failure;      // not empty: the remote's submit failed; the failover is at this frame
  };

  GroupSolver& backend() const;
  // The current backend's live tracks end: appended to ended_ as Deleted.
  void retireBackend();
  void failover(const Frame& frame, const std::string& reason);

  std::unique_ptr<RemoteGroupSolver> remote_;
  LocalFactory make_local_;
  std::unique_ptr<FailoverObserver> observer_;
  std::unique_ptr<GroupSolver> local_;  // set while failed over
  // What the current backend's last step returned; null when it has not stepped since it took
  // the group (it has no tracks then).
  const std::vector<TrackReport>* last_ = nullptr;
  bool replaced_ = false;             // this frame switched backend
  std::vector<TrackReport> ended_;    // this frame's ended tracks (old backend's local ids)
  std::deque<Submitted> submitted_;  // in submission (= frame) order
  bool remote_next_ = true;          // the next submitted frame goes to the remote
};

}  // namespace cort
