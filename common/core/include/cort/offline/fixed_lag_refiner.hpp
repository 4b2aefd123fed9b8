#pragma once
// FixedLagRefiner: the offline refinement (offline_track_buffer.hpp: backfill, interpolation,
// dropping short tracks) with a fixed delay, for live consumers that accept `lag` frames of it.
// When frame t is added, frame t - lag comes out, refined with everything frames up to t say:
//   - when the refinement has already decided it (no track can change it any more), exactly
//     the offline rows;
//   - otherwise what is known at frame t (OfflineTrackBuffer::finishKeepingUndecided): a gap
//     no match has closed yet is not filled, a tentative track not confirmed yet is not
//     backfilled, and a track still below min_track_hits is written as online (not judged short
//     before its life is known).
// So with a lag of at least what the refinement holds (OfflineTrackBuffer::maxHeldFrames) the
// rows are the offline ones, frame by frame, and with a lag of 0 they are the online ones. Each
// frame added comes out exactly once (add or finish), in order.
//
// Memory is the buffer's (bounded, see OfflineTrackBuffer) plus at most `lag` decided frames.
// Cost: a frame not decided at its time is refined on a copy of the buffer (its held frames and
// live tracks), once.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "cort/offline/offline_track_buffer.hpp"

namespace cort {

class FixedLagRefiner {
 public:
  using FrameRows = OfflineTrackBuffer::FrameRows;

  FixedLagRefiner(const OfflineParams& offline, const OutputParams& output, std::size_t lag);

  // Adds the next frame; returns the frame `lag` frames before it (none for the first `lag`).
  std::vector<FrameRows> add(const FrameResult& frame);
  // The run is over: the frames not returned yet, refined with the whole run.
  std::vector<FrameRows> finish();

  std::size_t lag() const { return lag_; }
  // Distinct track ids in the refinement's decided rows so far (OfflineTrackBuffer::reportedTracks).
  std::uint64_t reportedTracks() const { return buffer_.reportedTracks(); }
  std::size_t maxHeldFrames() const { return buffer_.maxHeldFrames(); }

 private:
  // The buffer's decided frames, with their positions (frames added before them).
  void collect(std::vector<FrameRows> decided);

  OfflineTrackBuffer buffer_;
  std::size_t lag_;
  std::size_t added_ = 0;    // frames added
  std::size_t emitted_ = 0;  // frames returned (positions 0 .. emitted_ - 1)
  std::size_t decided_ = 0;  // frames the buffer has returned (positions 0 .. decided_ - 1)
  std::deque<FrameRows> ready_;  // decided, not yet due: positions emitted_ .. decided_ - 1
};

}  // namespace cort
