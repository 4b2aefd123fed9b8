#include "cort/app/reported_track_count.hpp"

#include "cort/tracker/tracker.hpp"

namespace cort::app {

void ReportedTrackCount::add(const std::vector<TrackReport>& frame_tracks, const OutputParams& output) {
  for (const TrackReport& t : frame_tracks) add(t, isReported(t, output));
}

void ReportedTrackCount::add(const std::vector<TrackReport>& frame_tracks, const std::vector<bool>& reported) {
  for (std::size_t i = 0; i < frame_tracks.size(); ++i) add(frame_tracks[i], reported[i]);
}

}  // namespace cort::app
