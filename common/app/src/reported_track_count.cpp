#include "cort/app/reported_track_count.hpp"

#include "cort/tracker/tracker.hpp"

namespace cort::app {

void ReportedTrackCount::add(const std::vector<TrackReport>& frame_tracks, const OutputParams& output) {
  for (const TrackReport& t : frame_tracks) {
    if (t.state == TrackState::Deleted) {
      reported_live_.erase(t.id);  // its last appearance: the id is never seen again
    } else if (isReported(t, output) && reported_live_.insert(t.id).second) {
      ++count_;
    }
  }
}

void ReportedTrackCount::add(const std::vector<TrackReport>& frame_tracks, const std::vector<bool>& reported) {
  for (std::size_t i = 0; i < frame_tracks.size(); ++i) {
    const TrackReport& t = frame_tracks[i];
    if (t.state == TrackState::Deleted) {
      reported_live_.erase(t.id);
    } else if (reported[i] && reported_live_.insert(t.id).second) {
      ++count_;
    }
  }
}

}  // namespace cort::app
