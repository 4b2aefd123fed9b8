#include "cort/track/track_state.hpp"

namespace cort {

const char* toString(TrackState state) {
  switch (state) {
    case TrackState::Tentative: return "tentative";
    case TrackState::Effective: return "effective";
    case TrackState::Deleted: return "deleted";
  }
  return "?";
}

const char* toString(MatchStage stage) {
  switch (stage) {
    case MatchStage::None: return "none";
    case MatchStage::Geometry: return "geometry";
    case MatchStage::Appearance: return "appearance";
  }
  return "?";
}

}  // namespace cort
