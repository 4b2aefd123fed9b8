#pragma once
// One track inside a ClassSolver: motion, appearance, lifecycle and reported class.

#include <cstdint>
#include <utility>
#include <vector>

#include "cort/track/embedding_history.hpp"
#include "cort/track/kalman_filter.hpp"
#include "cort/track/track_lifecycle.hpp"

namespace cort {

// The reported class of a track in a multi-class group: the class with the largest sum of
// matched-detection scores over the track's life, ties going to the lower class id. A car that
// is called a van in two frames out of fifty stays a car; a single-class group needs no vote.
class ClassVote {
 public:
  ClassVote() = default;
  explicit ClassVote(std::size_t group_classes) : votes_(group_classes > 1 ? group_classes : 0, 0.0) {}
  explicit ClassVote(std::vector<double> votes) : votes_(std::move(votes)) {}  // a restored snapshot's
  const std::vector<double>& votes() const { return votes_; }

  void add(std::size_t position_in_group, double score) {
    if (!votes_.empty()) votes_[position_in_group] += score;
  }
  std::size_t winner() const {
    std::size_t best = 0;
    for (std::size_t i = 1; i < votes_.size(); ++i) {
      if (votes_[i] > votes_[best]) best = i;
    }
    return best;
  }

 private:
  std::vector<double> votes_;  // one per class of the group, fixed at birth
};

struct Track {
  std::uint64_t local_id = 0;
  KalmanBoxFilter filter;
  TrackLifecycle lifecycle;
  EmbeddingHistory appearance;  // sized on the first embedding (the model fixes the dimension)
  ClassVote vote;
  Box last_detection;
  KalmanBoxFilter last_observed;  // the filter right after the last match (for re-updates)
  float last_score = 0.0f;
  // This frame's match: index in Frame::detections, or -1.
  std::int32_t detection_index = -1;
  MatchStage stage = MatchStage::None;
};

}  // namespace cort
