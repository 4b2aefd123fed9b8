#pragma once
// What the tracker says about one track in one frame: the record that writers, the DDS track
// message and the tests consume.

#include <cstdint>

#include "cort/geometry/box.hpp"
#include "cort/track/track_state.hpp"
#include "cort/tracker/detection.hpp"

namespace cort {

struct TrackReport {
  std::uint64_t id = 0;  // unique across classes and groups, never reused in a run
  ClassId class_id = 0;  // the reported class (see ClassVote in track.hpp for the rule)
  Box box;               // filtered box, or the matched detection box (output.box)
  double vx = 0.0;       // Kalman centre velocity, pixels per frame
  double vy = 0.0;
  TrackState state = TrackState::Tentative;
  std::uint32_t age = 0;     // frames since birth (0 in the birth frame)
  std::uint32_t hits = 0;    // matched detections including the birth detection
  std::uint32_t misses = 0;  // consecutive frames without a match
  std::int32_t detection_index = -1;  // index in Frame::detections, -1 when not matched
  MatchStage stage = MatchStage::None;
  float score = 0.0f;  // score of the matched detection, or of the last one when dead-reckoning
};

// `r` as the report of its end when its solver goes (failover, a replaced backend): Deleted,
// matched to nothing, the rest as last reported.
inline TrackReport ended(TrackReport r) {
  r.state = TrackState::Deleted;
  r.detection_index = -1;
  r.stage = MatchStage::None;
  return r;
}

}  // namespace cort
