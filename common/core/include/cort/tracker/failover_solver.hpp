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

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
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

  // Hands the group back first when failed over and the remote is ready; then submits to the
  // remote (a SolverUnavailable fails over at once).
  void submit(const Frame& frame, const std::vector<int>& detections) override;
  // The remote's answer, or, after a failure now or before, the local solver's.
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override;
  std::size_t trackCount() const override;
  const StageTimings& timings() const override;
  const std::vector<TrackReport>* replaced() const override { return replaced_ ? &ended_ : nullptr; }

  bool remote() const { return local_ == nullptr; }  // the remote solver has the group

 private:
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
  std::optional<std::int64_t> submitted_;  // submit() ran for this frame number
};

}  // namespace cort
