#pragma once
// The paper's track state machine, on its own so it can be tested frame by frame.
//
//   birth ─▶ Tentative ──(in_patience consecutive matches)──▶ Effective
//               │ any miss                                        │ out_patience consecutive misses
//               ▼                                                 ▼
//            Deleted                                           Deleted
//
// in_counter counts the matches after the birth detection, so in_patience = 0 makes a track
// effective at birth and in_patience = 2 confirms it on its third consecutive detection. A birth
// detection scoring at least confirm_score (when it is > 0) also makes its track effective at
// birth: a confident detection needs no confirmation, a doubtful one still waits in_patience. An
// effective track dead-reckons on the Kalman prediction through misses 1 .. out_patience - 1 and
// is deleted at miss number out_patience (the paper's "out_counter reaches out_patience").

#include <cstdint>

#include "cort/track/track_state.hpp"

namespace cort {

struct LifecycleParams {
  int in_patience = 2;
  int out_patience = 30;
  double confirm_score = 0.0;  // 0 = off
};

class TrackLifecycle {
 public:
  TrackLifecycle() : TrackLifecycle(LifecycleParams{}) {}
  explicit TrackLifecycle(const LifecycleParams& params);
  // A track born from a detection of this score (confirm_score applies).
  TrackLifecycle(const LifecycleParams& params, double birth_score);
  // A lifecycle at given counters (a restored snapshot).
  TrackLifecycle(const LifecycleParams& params, TrackState state, std::uint32_t in_counter, std::uint32_t age,
                 std::uint32_t hits, std::uint32_t misses)
      : params_(params), state_(state), in_counter_(in_counter), age_(age), hits_(hits), misses_(misses) {}

  void beginFrame() { ++age_; }  // once per frame, before matching
  void onMatch();
  void onMiss();

  TrackState state() const { return state_; }
  bool isTentative() const { return state_ == TrackState::Tentative; }
  bool isEffective() const { return state_ == TrackState::Effective; }
  bool isDeleted() const { return state_ == TrackState::Deleted; }
  std::uint32_t age() const { return age_; }
  std::uint32_t hits() const { return hits_; }
  std::uint32_t misses() const { return misses_; }
  std::uint32_t inCounter() const { return in_counter_; }

 private:
  LifecycleParams params_;
  TrackState state_ = TrackState::Tentative;
  std::uint32_t in_counter_ = 0;
  std::uint32_t age_ = 0;
  std::uint32_t hits_ = 1;  // the birth detection
  std::uint32_t misses_ = 0;
};

}  // namespace cort
