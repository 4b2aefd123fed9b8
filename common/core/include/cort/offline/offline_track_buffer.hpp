#pragma once
// Offline refinement of a finished sequence: what a tracker can report once it has seen the
// future, for batch runs (cort-track) only. A real-time consumer never uses this.
//
//   backfill_tentative     a track that got confirmed also reports the frames in which it was
//                          still tentative (online, those frames had to wait for confirmation)
//   max_interpolation_gap  a gap of up to this many frames between two matches of the same track
//                          reports boxes interpolated on a straight line between the two matched
//                          boxes, instead of nothing (or the dead-reckoned prediction)
//   min_track_hits         a track matched fewer times than this over its whole life is dropped:
//                          short-lived tracks are mostly clutter that happened to persist
//
// Memory is the whole sequence's reports: fine for files, which is the only place it is used.

#include <cstdint>
#include <utility>
#include <vector>

#include "cort/tracker/tracker.hpp"

namespace cort {

class OfflineTrackBuffer {
 public:
  OfflineTrackBuffer(const OfflineParams& offline, const OutputParams& output);

  void add(const FrameResult& frame);

  // The rows to report per frame, in the order frames were added, ids ascending within a frame.
  std::vector<std::pair<std::int64_t, std::vector<TrackReport>>> finish() const;

 private:
  OfflineParams offline_;
  OutputParams output_;
  std::vector<std::int64_t> frames_;
  std::vector<std::vector<TrackReport>> reports_;
};

}  // namespace cort
