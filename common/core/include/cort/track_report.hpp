#pragma once
// What the tracker says about one track in one frame: the record that writers, the DDS track
// message and the tests consume.

#include <cstdint>

#include "cort/box.hpp"
#include "cort/detection.hpp"

namespace cort {

enum class TrackState : std::uint8_t {
  Tentative = 0,  // born, not yet matched in_patience consecutive times
  Effective = 1,  // confirmed; may be dead-reckoning through misses
  Deleted = 2,    // reported once, in the frame it is removed, then forgotten
};

// Which cascade stage matched the track in this frame.
enum class MatchStage : std::uint8_t { None = 0, Geometry = 1, Appearance = 2 };

const char* toString(TrackState state);
const char* toString(MatchStage stage);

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

}  // namespace cort
