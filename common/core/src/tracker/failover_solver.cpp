#include "cort/tracker/failover_solver.hpp"

#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace cort {

namespace {

// The first difference between what the replayed solver reports and what the remote answered
// for the same frame, empty when none: the same tracks in the same states and boxes are expected
// (detection indices differ: the remote's are frame-level). A state from another solver (a
// diverged peer) would differ.
std::string firstDifference(const std::vector<TrackReport>& replayed, const std::vector<TrackReport>& answered) {
  if (replayed.size() != answered.size())
    return std::to_string(replayed.size()) + " tracks, the remote answered " + std::to_string(answered.size());
  for (std::size_t i = 0; i < replayed.size(); ++i) {
    const TrackReport& a = replayed[i];
    const TrackReport& b = answered[i];
    if (a.id != b.id || a.state != b.state || a.hits != b.hits || a.misses != b.misses || a.class_id != b.class_id ||
        a.box != b.box)
      return "track " + std::to_string(a.id) + " differs from the remote's track " + std::to_string(b.id);
  }
  return {};
}

}  // namespace

FailoverSolver::FailoverSolver(std::unique_ptr<RemoteGroupSolver> remote, LocalFactory make_local,
                               std::unique_ptr<FailoverObserver> observer, Recovery recovery)
    : remote_(std::move(remote)), make_local_(std::move(make_local)), observer_(std::move(observer)),
      recovery_(recovery) {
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

void FailoverSolver::letGoOfOldestKept() {
  spare_.push_back(std::move(kept_.front()));
  kept_.pop_front();
}

void FailoverSolver::keep(const Frame& frame, const std::vector<int>& detections) {
  // Into a frame let go of earlier when there is one: its vectors keep their capacity, so a
  // group in steady state allocates nothing here.
  Frame k;
  if (!spare_.empty()) {
    k = std::move(spare_.back());
    spare_.pop_back();
  }
  k.number = frame.number;
  k.detections.clear();
  for (int d : detections) k.detections.push_back(frame.detections[static_cast<std::size_t>(d)]);
  k.embedded.clear();
  if (frame.hasEmbeddings()) {
    k.embeddings.resize(static_cast<Eigen::Index>(detections.size()), frame.embeddings.cols());
    for (std::size_t i = 0; i < detections.size(); ++i)
      k.embeddings.row(static_cast<Eigen::Index>(i)) = frame.embeddings.row(detections[i]);
    if (!frame.embedded.empty()) {
      for (int d : detections) k.embedded.push_back(frame.embedded[static_cast<std::size_t>(d)]);
    }
  } else {
    k.embeddings.resize(0, 0);
  }
  kept_.push_back(std::move(k));
  if (kept_.size() > kMaxReplayFrames) {
    kept_after_ = kept_.front().number;
    letGoOfOldestKept();
  }
  // The newest state the remote published for a frame it answered: what came before is covered.
  const std::optional<std::int64_t> covered = remote_->stateFrameAtMost(frame.number);
  if (!covered || (kept_after_ && *covered <= *kept_after_)) return;
  if (handed_ && *covered <= handed_->last_frame) return;  // (an older solver's)
  handed_.reset();
  while (!kept_.empty() && kept_.front().number <= *covered) letGoOfOldestKept();
  kept_after_ = *covered;
}

std::unique_ptr<ClassSolver> FailoverSolver::recover(const Frame& frame, std::string& why) {
  std::optional<GroupSnapshot> state;
  try {
    state = remote_->stateBefore(frame.number);
  } catch (const std::invalid_argument& e) {
    why = e.what();
  }
  if (handed_ && (!state || state->last_frame < handed_->last_frame)) state = std::move(handed_);
  if (!state) {
    if (why.empty()) why = "no state of the remote solver arrived before frame " + std::to_string(frame.number);
    return nullptr;
  }
  const std::string after = "the state after frame " + std::to_string(state->last_frame);
  if (kept_after_ && state->last_frame < *kept_after_) {
    why = after + " is older than the frames kept for a replay (after frame " + std::to_string(*kept_after_) + ")";
    return nullptr;
  }
  std::unique_ptr<ClassSolver> local = make_local_();
  if (!local) throw std::logic_error("FailoverSolver: the local solver factory returned null");
  try {
    local->restore(*state);
  } catch (const std::invalid_argument& e) {
    why = after + " is refused: " + e.what();
    return nullptr;
  }
  std::size_t replayed = 0;
  const std::vector<TrackReport>* reports = nullptr;
  std::vector<int> all;  // a kept frame holds only the group's detections: all of them
  for (const Frame& k : kept_) {
    if (state->stepped && k.number <= state->last_frame) continue;
    all.resize(k.detections.size());
    std::iota(all.begin(), all.end(), 0);
    try {
      reports = &local->step(k, all);
    } catch (const std::exception& e) {
      why = after + ": frame " + std::to_string(k.number) + " cannot be stepped again: " + e.what();
      return nullptr;
    }
    ++replayed;
  }
  if (reports != nullptr && last_ != nullptr) {
    const std::string difference = firstDifference(*reports, *last_);
    if (!difference.empty()) {
      why = after + " replayed to frame " + std::to_string(kept_.back().number) +
            " does not give the remote's answer (" + difference + ")";
      return nullptr;
    }
  }
  if (observer_) observer_->onStateRecovered(frame.number, state->last_frame, replayed);
  return local;
}

void FailoverSolver::failover(const Frame& frame, const std::string& reason) {
  if (observer_) observer_->onFailover(frame.number, reason);
  std::string why;
  std::unique_ptr<ClassSolver> recovered = recovery_ == Recovery::On ? recover(frame, why) : nullptr;
  kept_.clear();
  kept_after_.reset();
  handed_.reset();
  if (recovered) {
    // The same tracks under the same local ids: nothing is replaced, the Tracker's ids go on.
    local_ = std::move(recovered);
    return;
  }
  const std::size_t ended_before = ended_.size();  // (a hand-back in this step may have ended some)
  retireBackend();
  const bool live = ended_.size() > ended_before;
  local_ = make_local_();
  if (!local_) throw std::logic_error("FailoverSolver: the local solver factory returned null");
  if (!observer_ || recovery_ == Recovery::Off) return;
  if (live) {
    observer_->onStateLost(frame.number, why);
  } else {
    observer_->onNothingToRecover(frame.number);
  }
}

void FailoverSolver::submit(const Frame& frame, const std::vector<int>& detections) {
  if (submitted_.size() >= kMaxSubmitted)
    throw std::logic_error("FailoverSolver::submit: more than " + std::to_string(kMaxSubmitted) + " frames in flight");
  Submitted s;
  s.frame = frame.number;
  if (!remote_next_ && remote_->ready()) {
    s.hand_back = true;
    remote_next_ = true;
    deferring_ = recovery_ == Recovery::On;
  }
  if (remote_next_) {
    s.remote = true;
    if (deferring_) {
      s.deferred_frame = &frame;
      s.deferred_detections = &detections;
    } else {
      try {
        remote_->submit(frame, detections);
      } catch (const SolverUnavailable& e) {
        s.failure = e.what();
        remote_next_ = false;  // the frames after it are solved locally (until ready())
      }
    }
  }
  submitted_.push_back(std::move(s));
}

void FailoverSolver::handBackWithState(Submitted& s) {
  deferring_ = false;
  if (local_) {
    GroupSnapshot state = local_->snapshot();
    const bool carried = remote_->resumeFrom(state);
    if (carried) {
      // The remote goes on with the local tracks: nothing is replaced. Their last reports
      // outlive the local solver, for a failover of this very frame to end them.
      if (last_ != nullptr) {
        held_ = *last_;
        last_ = &held_;
      }
      handed_ = std::move(state);
      kept_.clear();
      kept_after_ = handed_->last_frame;
    } else {
      retireBackend();
    }
    local_.reset();
    if (observer_) {
      observer_->onHandBack(s.frame);
      observer_->onStateHandedBack(s.frame, carried);
    }
  }
  // This frame and the deferred ones after it go to the remote now, in order; from the first
  // that cannot be sent on, they are solved locally (that one fails over when stepped).
  const auto send = [this](Submitted& x) {
    try {
      remote_->submit(*x.deferred_frame, *x.deferred_detections);
    } catch (const SolverUnavailable& e) {
      x.failure = e.what();
    }
    x.deferred_frame = nullptr;
    x.deferred_detections = nullptr;
    return x.failure.empty();
  };
  bool sent = send(s);
  for (Submitted& later : submitted_) {
    if (later.deferred_frame == nullptr) continue;
    if (sent) {
      sent = send(later);
    } else {
      later = Submitted{later.frame, false, false, {}, nullptr, nullptr};
    }
  }
  if (!sent) remote_next_ = false;
}

const std::vector<TrackReport>& FailoverSolver::step(const Frame& frame, const std::vector<int>& detections) {
  if (submitted_.empty()) submit(frame, detections);
  if (submitted_.front().frame != frame.number)
    throw std::logic_error("FailoverSolver::step: frame " + std::to_string(frame.number) +
                           " is not the next submitted frame " + std::to_string(submitted_.front().frame));
  Submitted s = std::move(submitted_.front());
  submitted_.pop_front();
  replaced_ = false;
  ended_.clear();
  if (s.deferred_frame != nullptr) {
    handBackWithState(s);
  } else if (s.hand_back && local_) {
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
        if (recovery_ == Recovery::On) keep(frame, detections);
        return *last_;
      } catch (const SolverUnavailable& e) {
        std::size_t later = 0;
        for (const Submitted& f : submitted_) later += f.remote ? 1 : 0;
        if (observer_ && later > 0) observer_->onFailoverInFlight(frame.number, later);
        failover(frame, e.what());
        // The frames in flight after this one were sent to the failed remote, whose tracks are
        // lost: they are solved locally, in order, when stepped (the remote dropped them).
        for (Submitted& later : submitted_) later = Submitted{later.frame, false, false, {}, nullptr, nullptr};
        remote_next_ = false;
        deferring_ = false;
      }
    }
  }
  // (Always set here: a frame given to the local solver follows the failure that created it.)
  if (!local_) failover(frame, "the remote solver failed earlier");
  last_ = &local_->step(frame, detections);
  return *last_;
}

}  // namespace cort
