#include "cort/track/track_lifecycle.hpp"

namespace cort {

TrackLifecycle::TrackLifecycle(const LifecycleParams& params) : params_(params) {
  if (params_.in_patience <= 0) state_ = TrackState::Effective;
}

TrackLifecycle::TrackLifecycle(const LifecycleParams& params, double birth_score) : TrackLifecycle(params) {
  if (params_.confirm_score > 0.0 && birth_score >= params_.confirm_score) state_ = TrackState::Effective;
}

void TrackLifecycle::onMatch() {
  if (state_ == TrackState::Deleted) return;
  ++hits_;
  misses_ = 0;
  if (state_ == TrackState::Tentative) {
    ++in_counter_;
    if (in_counter_ >= static_cast<std::uint32_t>(params_.in_patience)) state_ = TrackState::Effective;
  }
}

void TrackLifecycle::onMiss() {
  if (state_ == TrackState::Deleted) return;
  ++misses_;
  if (state_ == TrackState::Tentative ||
      misses_ >= static_cast<std::uint32_t>(params_.out_patience)) {
    state_ = TrackState::Deleted;
  }
}

}  // namespace cort
