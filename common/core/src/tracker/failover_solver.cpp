#include "cort/tracker/failover_solver.hpp"

#include <stdexcept>
#include <utility>

namespace cort {

FailoverSolver::FailoverSolver(std::unique_ptr<RemoteGroupSolver> remote, LocalFactory make_local,
                               std::unique_ptr<FailoverObserver> observer)
    : remote_(std::move(remote)), make_local_(std::move(make_local)), observer_(std::move(observer)) {
  if (!remote_) throw std::invalid_argument("FailoverSolver: null remote solver");
  if (!make_local_) throw std::invalid_argument("FailoverSolver: no local solver factory");
}

GroupSolver& FailoverSolver::backend() const {
  if (local_) return *local_;
  return *remote_;
}

std::size_t FailoverSolver::trackCount() const { return last_ == nullptr ? 0 : backend().trackCount(); }

const StageTimings& FailoverSolver::timings() const { return backend().timings(); }

void FailoverSolver::retireBackend() {
  replaced_ = true;
  if (last_ != nullptr) {
    for (const TrackReport& r : *last_) {
      if (r.state != TrackState::Deleted) ended_.push_back(ended(r));
    }
  }
  last_ = nullptr;
}

void FailoverSolver::failover(const Frame& frame, const std::string& reason) {
  retireBackend();
  local_ = make_local_();
  if (!local_) throw std::logic_error("FailoverSolver: the local solver factory returned null");
  if (observer_) observer_->onFailover(frame.number, reason);
}

void FailoverSolver::submit(const Frame& frame, const std::vector<int>& detections) {
  submitted_ = frame.number;
  replaced_ = false;
  ended_.clear();
  if (local_) {
    if (!remote_->ready()) return;  // step() solves it locally
    retireBackend();  // reads the local solver's last reports: before it goes
    local_.reset();
    if (observer_) observer_->onHandBack(frame.number);
  }
  try {
    remote_->submit(frame, detections);
  } catch (const SolverUnavailable& e) {
    failover(frame, e.what());
  }
}

const std::vector<TrackReport>& FailoverSolver::step(const Frame& frame, const std::vector<int>& detections) {
  if (submitted_ != frame.number) submit(frame, detections);
  submitted_.reset();
  if (!local_) {
    try {
      last_ = &remote_->step(frame, detections);
      if (observer_) observer_->onRemoteFrame(frame.number);
      return *last_;
    } catch (const SolverUnavailable& e) {
      failover(frame, e.what());
    }
  }
  last_ = &local_->step(frame, detections);
  return *last_;
}

}  // namespace cort
