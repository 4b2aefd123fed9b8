#pragma once
// ReportedTrackCount: how many distinct track ids a stream has reported, in memory bounded by the
// tracks alive at once (not by every id ever seen), so a 24-hour run stays as small as a
// one-minute one.
//
// It relies on FrameResult's contract: every live track is in every frame's result and a deleted
// one appears exactly once more, as Deleted. An id is counted the first frame it is reported
// (isReported) and forgotten when it is deleted; ids are never reused by a Tracker.

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "cort/tracker/track_report.hpp"
#include "cort/tracker/tracker_config.hpp"

namespace cort::app {

class ReportedTrackCount {
 public:
  void add(const std::vector<TrackReport>& frame_tracks, const OutputParams& output);
  // The same with the choice made already: frame_tracks[i] is reported when reported[i] (the
  // tracker's Track.reported, as cort/tracks carries it). Same size as frame_tracks.
  void add(const std::vector<TrackReport>& frame_tracks, const std::vector<bool>& reported);
  // One track of a frame: counted the first frame it is reported, forgotten when Deleted.
  void add(const TrackReport& track, bool reported) {
    if (track.state == TrackState::Deleted) {
      reported_live_.erase(track.id);  // its last appearance: the id is never seen again
    } else if (reported && reported_live_.insert(track.id).second) {
      ++count_;
    }
  }
  std::uint64_t count() const { return count_; }
  // Ids reported and not yet deleted: what the memory is proportional to.
  std::size_t live() const { return reported_live_.size(); }

 private:
  std::unordered_set<std::uint64_t> reported_live_;
  std::uint64_t count_ = 0;
};

}  // namespace cort::app
