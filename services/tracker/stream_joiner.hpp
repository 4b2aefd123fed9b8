#pragma once
// Joins each stream's detection frames with their embeddings, waiting a bounded time.
//
// The re-ID process publishes embeddings some milliseconds after the detector publishes the
// detections they belong to, or not at all. The tracker cannot stall on a missing embedding
// message, so a frame waits at most `max_wait` and is then tracked IoU-only (stage 2 skipped),
// and the event is counted. Embeddings that arrive after their frame was released are counted and
// dropped. Everything is bounded: at most `max_pending` frames wait per stream.
//
// Embeddings of a stream come in frame order (one re-ID writer per stream, RELIABLE or not,
// keeps its order): once a later frame has been joined with its embeddings, a waiting frame's
// will not come (the re-ID skipped the frame, or its message was lost), and the frame is
// released IoU-only at once instead of at its deadline (counted as skipped). So is a frame whose
// embeddings message says it has none (no columns: dimension 0). Only joined embeddings count:
// one for a frame that never comes (a far-off number from a buggy peer) changes nothing.
//
// A stream's run can end (an end-of-stream message, or a frame number going back: the
// publisher restarted): endStream() hands out the frames still waiting and forgets the stream.
// A restarted publisher's first embeddings can arrive before the detections that show the
// restart, and then look stale (their frame number was released already): the last few such
// embeddings are kept, and endStream(..., restarting = true) offers them to the new run.
//
// full() is the back-pressure signal: the service stops taking detections while a stream has
// max_pending frames waiting and its embeddings are still coming, so it does not release frames
// IoU-only merely because the detections' topic ran ahead of the embeddings' one. A stream whose
// embeddings have stopped (its re-ID is down) holds nobody back after one max_wait.
//
// No DDS in here: the service feeds it from its readers, and the tests feed it directly with
// a fake clock.

#include <chrono>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cort/tracker/detection.hpp"

namespace cort::service {

struct JoinedFrame {
  std::string stream;
  Frame frame;             // embeddings filled when they arrived in time
  bool iou_only = false;   // embeddings were expected but late or missing
};

struct JoinStats {
  std::uint64_t joined = 0;          // frames released with their embeddings
  std::uint64_t late = 0;            // frames released IoU-only after max_wait
  std::uint64_t overflow = 0;        // frames released IoU-only because max_pending was reached
  std::uint64_t skipped = 0;         // frames released IoU-only as a later frame's embeddings came
  std::uint64_t stale_embeddings = 0;  // embeddings for a frame already released (dropped)
  std::uint64_t mismatched_embeddings = 0;  // row count differs from the detection count (dropped)
  std::uint64_t run_end = 0;         // frames released IoU-only because their stream's run ended first
};

class StreamJoiner {
 public:
  using Clock = std::chrono::steady_clock;

  // expect_embeddings = false: every frame is released as soon as it arrives.
  StreamJoiner(bool expect_embeddings, std::chrono::microseconds max_wait, std::size_t max_pending = 64);

  void addDetections(const std::string& stream, Frame frame, Clock::time_point now);
  void addEmbeddings(const std::string& stream, std::int64_t frame, EmbeddingMatrix embeddings,
                     Clock::time_point now);

  // Frames ready at `now`: stream by stream (in name order), each stream's in arrival order. Call
  // after every add and on a timer.
  std::vector<JoinedFrame> release(Clock::time_point now);

  // When the next waiting frame times out (Clock::time_point::max() when none waits).
  Clock::time_point nextDeadline() const;

  // A stream has max_pending frames waiting for their embeddings (one more frame of it would
  // push the oldest out IoU-only: overflow), and its embeddings have not been silent for
  // max_wait (counted from the later of the last frame joined and the oldest waiting frame:
  // embeddings for frames that never come are no sign of life). The
  // service takes no detections while it is full, so a publisher that outruns its re-ID waits in
  // the tracker's input queue and then in DDS (reliable input is flow-controlled, topic_io.hpp);
  // every stream's detections wait with it, as behind a slow tracker. Overflow is left for a
  // stream whose re-ID went silent, and for callers that add regardless.
  bool full(Clock::time_point now) const;

  // The run of `stream` ends: its waiting frames, in arrival order, ready or not (IoU-only, and
  // counted in run_end, when their embeddings have not come), and the stream is forgotten. With
  // `restarting`, a new run of the stream follows at once: the embeddings that came for frame
  // numbers already released are kept for it (those it uses are no longer counted stale), and so
  // are those that came early for frames numbered `keep_from` or more (the number of the frame
  // that starts the next run, a jump ahead or a restart back: it came after its embeddings).
  std::vector<JoinedFrame> endStream(const std::string& stream, bool restarting,
                                     std::int64_t keep_from = std::numeric_limits<std::int64_t>::max());
  // Streams the joiner holds state for (bounded by the streams that are running).
  std::size_t streams() const { return streams_.size(); }

  const JoinStats& stats() const { return stats_; }

 private:
  struct Pending {
    Frame frame;
    Clock::time_point deadline;
    bool has_embeddings = false;
  };
  struct StreamState {
    std::deque<Pending> frames;
    std::map<std::int64_t, EmbeddingMatrix> early;  // embeddings that came before their frame
    std::int64_t last_released = INT64_MIN;
    std::int64_t newest_joined = INT64_MIN;  // the run's highest frame joined with its embeddings
    Clock::time_point joined_at = Clock::time_point::min();  // when a frame was last joined
    // Embeddings that came for a frame number already released (counted stale), the last
    // kMaxBehind to come: a restart may show they were the next run's. Those in `early` that
    // came from here are in `adopted`.
    std::deque<std::pair<std::int64_t, EmbeddingMatrix>> behind;
    std::set<std::int64_t> adopted;
  };
  static constexpr std::size_t kMaxBehind = 8;

  // Moves p.frame's embeddings from s.early when they are there.
  void joinEarly(StreamState& s, Pending& p, Clock::time_point now);
  // Gives p the embeddings of its frame (no columns: none, dimension 0, which leaves a frame with
  // detections without embeddings but joined all the same); false when their row count is not its
  // detection count (counted, not used).
  bool join(StreamState& s, Pending& p, EmbeddingMatrix embeddings, Clock::time_point now);

  bool expect_embeddings_;
  std::chrono::microseconds max_wait_;
  std::size_t max_pending_;
  std::map<std::string, StreamState> streams_;
  JoinStats stats_;
};

}  // namespace cort::service
