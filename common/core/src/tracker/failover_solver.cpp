#include "cort/tracker/failover_solver.hpp"

#include <stdexcept>
#include <string>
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
  if (submitted_.size() >= kMaxSubmitted)
    throw std::logic_error("FailoverSolver::submit: more than " + std::to_string(kMaxSubmitted) + " frames in flight");
  Submitted s;
  s.frame = frame.number;
  if (!remote_next_ && remote_->ready()) {
    s.hand_back = true;
    remote_next_ = true;
  }
  if (remote_next_) {
    s.remote = true;
    try {
      remote_->submit(frame, detections);
    } catch (const SolverUnavailable& e) {
      s.failure = e.what();
      remote_next_ = false;  // the frames after it are solved locally (until ready())
    }
  }
  submitted_.push_back(std::move(s));
}

const std::vector<TrackReport>& FailoverSolver::step(const Frame& frame, const std::vector<int>& detections) {
  if (submitted_.empty()) submit(frame, detections);
  if (submitted_.front().frame != frame.number)
    throw std::logic_error("FailoverSolver::step: frame " + std::to_string(frame.number) +
                           " is not the next submitted frame " + std::to_string(submitted_.front().frame));
  const Submitted s = std::move(submitted_.front());
  submitted_.pop_front();
  replaced_ = false;
  ended_.clear();
  if (s.hand_back && local_) {
    retireBackend();  // reads the local solver's last reports: before it goes
    local_.reset();
    if (observer_) observer_->onHandBack(frame.number);
  }
  if (s.remote && local_ == nullptr) {
    if (!s.failure.empty()) {
      failover(frame, s.failure);
    } else {
      try {
        last_ = &remote_->step(frame, detections);
        if (observer_) observer_->onRemoteFrame(frame.number);
        return *last_;
      } catch (const SolverUnavailable& e) {
        std::size_t later = 0;
        for (const Submitted& f : submitted_) later += f.remote ? 1 : 0;
        if (observer_ && later > 0) observer_->onFailoverInFlight(frame.number, later);
        failover(frame, e.what());
        // The frames in flight after this one were sent to the failed remote, whose tracks are
        // lost: they are solved locally, in order, when stepped (the remote dropped them).
        for (Submitted& later : submitted_) later = Submitted{later.frame, false, false, {}};
        remote_next_ = false;
      }
    }
  }
  // (Always set here: a frame given to the local solver follows the failure that created it.)
  if (!local_) failover(frame, "the remote solver failed earlier");
  last_ = &local_->step(frame, detections);
  return *last_;
}

}  // namespace cort
