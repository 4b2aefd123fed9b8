#pragma once
// A track's state in the paper's lifecycle, and which cascade stage matched it in a frame.

#include <cstdint>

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

}  // namespace cort
