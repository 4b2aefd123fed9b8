#pragma once
// Offline refinement of a sequence: what a tracker can report once it has seen the future, for
// batch runs (cort-track) only. A real-time consumer never uses this.
//
//   backfill_tentative     a track that got confirmed also reports the frames in which it was
//                          still tentative (online, those frames had to wait for confirmation)
//   max_interpolation_gap  a gap of up to this many frames between two matches of the same track
//                          reports boxes interpolated on a straight line between the two matched
//                          boxes, instead of nothing (or the dead-reckoned prediction)
//   min_track_hits         a track matched fewer times than this over its whole life is dropped:
//                          short-lived tracks are mostly clutter that happened to persist
//
// Frames go in one by one (add) and come out, final, as soon as nothing can change them any more
// (take), so memory is bounded by what is still undecided, not by the sequence length. A frame is
// held while some track may still write into it:
//   - a track not yet known to be kept: its reports wait until its hits reach min_track_hits or
//     it ends (then it is dropped, or written); with backfill_tentative, a track's tentative
//     reports wait until it is confirmed or ends;
//   - the unmatched reports since a track's last match, while a match within
//     max_interpolation_gap reports can still come: at most max_interpolation_gap frames.
// The tracker bounds the first: an unconfirmed track ends after track.in_patience misses, and a
// confirmed one after track.out_patience misses, so a track reaches min_track_hits or ends within
// about min_track_hits x (patience + 1) frames. heldFrames()/maxHeldFrames() say what was held.
//
// The rows are the same as refining the whole sequence at once would give, frame by frame. This
// relies on FrameResult's contract: a track reports in every frame from its birth to the frame
// that reports it Deleted; a track missing from a frame has ended.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <utility>
#include <vector>

#include "cort/tracker/tracker.hpp"

namespace cort {

class OfflineTrackBuffer {
 public:
  using FrameRows = std::pair<std::int64_t, std::vector<TrackReport>>;  // frame number, rows

  OfflineTrackBuffer(const OfflineParams& offline, const OutputParams& output);

  void add(const FrameResult& frame);

  // The frames that became final since the last take(), in the order they were added, ids
  // ascending within a frame. Each frame added comes out exactly once (take or finish).
  std::vector<FrameRows> take();
  // The sequence is over: every track has ended. The frames not taken yet, as take() gives them.
  std::vector<FrameRows> finish();
  // The frames not taken yet as if the sequence were over, except that a track not yet known to
  // be kept (hits still below min_track_hits) is written as the online output policy writes it
  // (isReported) instead of being dropped: what is known so far, without judging a track that
  // may still grow. For a fixed-lag output (fixed_lag_refiner.hpp); like finish(), it ends the
  // buffer (use it on a copy).
  std::vector<FrameRows> finishKeepingUndecided();

  std::size_t heldFrames() const { return frames_.size(); }  // added, not yet taken
  std::size_t maxHeldFrames() const { return max_held_frames_; }
  // Distinct track ids in the rows decided so far (a row is never taken back once written).
  std::uint64_t reportedTracks() const { return reported_tracks_; }

 private:
  struct Entry {
    std::size_t position;  // of its frame, counted from the first frame added
    TrackReport report;
  };
  struct Life {
    std::deque<Entry> waiting;  // not processed yet: see the class comment
    std::size_t index = 0;      // life index (report count) of the next report
    std::size_t last_seen = 0;  // position of its latest report
    bool confirmed = false;     // reported Effective so far
    std::uint32_t hits = 0;     // the most hits reported so far
    bool kept = false;          // hits reached min_track_hits
    bool has_match = false;
    std::size_t last_match = 0;  // life index of the latest matched report
    Box last_match_box;
    std::deque<Entry> since_match;  // the reports after it, while a fill may still come
    bool wrote_row = false;
  };

  void process(std::uint64_t id, Life& life, bool ended);
  // A track not known to be kept, at finishKeepingUndecided: its waiting reports as online.
  void writeAsOnline(std::uint64_t id, Life& life);
  void processEntry(std::uint64_t id, Life& life, const Entry& entry);
  std::vector<TrackReport>& rowsAt(std::size_t position);
  void write(std::uint64_t id, Life& life, std::size_t position, const TrackReport& row);
  std::size_t heldFrom(const Life& life) const;  // first position it may still write to

  OfflineParams offline_;
  OutputParams output_;
  std::deque<FrameRows> frames_;  // frames_[i] is position base_ + i
  std::size_t base_ = 0;
  std::size_t next_position_ = 0;
  std::map<std::uint64_t, Life> lives_;  // the tracks not ended, by id
  std::size_t max_held_frames_ = 0;
  std::uint64_t reported_tracks_ = 0;
};

}  // namespace cort
