#include "tracker/stream_joiner.hpp"

#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace cort::service {
namespace {

using namespace std::chrono_literals;
using Clock = StreamJoiner::Clock;

Frame frameOf(std::int64_t n, int detections) {
  Frame f;
  f.number = n;
  for (int i = 0; i < detections; ++i) f.detections.push_back({0, 0.9f, {0, 0, 10, 10}});
  return f;
}

EmbeddingMatrix rows(int n) { return EmbeddingMatrix::Ones(n, 4); }

// Released frames as (frame number, tracked IoU-only) pairs, in release order.
using Released = std::vector<std::pair<std::int64_t, bool>>;
Released numbersAndIouOnly(const std::vector<JoinedFrame>& out) {
  Released v;
  for (const JoinedFrame& j : out) v.emplace_back(j.frame.number, j.iou_only);
  return v;
}

// Frames 0 .. n - 1 of `stream`, each joined with its embeddings (they come first) and released:
// a run under way. Returns how many were released.
std::size_t runJoined(StreamJoiner& j, const std::string& stream, int n, StreamJoiner::Clock::time_point t) {
  for (int f = 0; f < n; ++f) {
    j.addEmbeddings(stream, f, rows(1), t);
    j.addDetections(stream, frameOf(f, 1), t);
  }
  return j.release(t).size();
}

TEST(StreamJoiner, JoinsEmbeddingsThatArriveInTime) {
  StreamJoiner j(true, 5ms);
  const auto t0 = Clock::time_point{};
  j.addDetections("cam0", frameOf(1, 2), t0);
  EXPECT_TRUE(j.release(t0 + 1ms).empty());  // waiting for its embeddings
  j.addEmbeddings("cam0", 1, rows(2), t0 + 2ms);
  const auto out = j.release(t0 + 2ms);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].iou_only);
  EXPECT_EQ(out[0].frame.embeddings.rows(), 2);
  EXPECT_EQ(j.stats().joined, 1u);
}

TEST(StreamJoiner, LateFrameIsTrackedIouOnlyAndItsEmbeddingsDropped) {
  StreamJoiner j(true, 5ms);
  const auto t0 = Clock::time_point{};
  j.addDetections("cam0", frameOf(1, 1), t0);
  EXPECT_EQ(j.nextDeadline(), t0 + 5ms);
  const auto out = j.release(t0 + 5ms);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].iou_only);
  EXPECT_FALSE(out[0].frame.hasEmbeddings());
  EXPECT_EQ(j.stats().late, 1u);
  j.addEmbeddings("cam0", 1, rows(1), t0 + 6ms);
  EXPECT_EQ(j.stats().stale_embeddings, 1u);
}

TEST(StreamJoiner, EmbeddingsBeforeDetectionsAreHeld) {
  StreamJoiner j(true, 5ms);
  const auto t0 = Clock::time_point{};
  j.addEmbeddings("cam0", 7, rows(3), t0);
  j.addDetections("cam0", frameOf(7, 3), t0 + 1ms);
  const auto out = j.release(t0 + 1ms);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].frame.hasEmbeddings());
}

TEST(StreamJoiner, FramesLeaveInOrderAndStreamsAreIndependent) {
  StreamJoiner j(true, 5ms);
  const auto t0 = Clock::time_point{};
  j.addDetections("cam0", frameOf(1, 1), t0);
  j.addDetections("cam0", frameOf(2, 1), t0);
  j.addDetections("cam0", frameOf(3, 1), t0 + 1ms);
  j.addDetections("cam1", frameOf(1, 1), t0);
  j.addEmbeddings("cam1", 1, rows(1), t0);
  auto out = j.release(t0 + 1ms);  // cam1's frame does not wait for cam0's
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].stream, "cam1");
  out = j.release(t0 + 5ms);  // frames 1 and 2 of cam0 time out, in order; frame 3 waits on
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].frame.number, 1);
  EXPECT_TRUE(out[0].iou_only);
  EXPECT_EQ(out[1].frame.number, 2);
  EXPECT_EQ(j.stats().late, 2u);
  j.addEmbeddings("cam0", 3, rows(1), t0 + 5ms);
  out = j.release(t0 + 5ms);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].iou_only);
}

TEST(StreamJoiner, MismatchedEmbeddingsAreCountedNotUsed) {
  StreamJoiner j(true, 5ms);
  const auto t0 = Clock::time_point{};
  j.addDetections("cam0", frameOf(1, 2), t0);
  j.addEmbeddings("cam0", 1, rows(3), t0);
  EXPECT_EQ(j.stats().mismatched_embeddings, 1u);
  EXPECT_TRUE(j.release(t0 + 5ms).front().iou_only);
}

TEST(StreamJoiner, BoundedPendingAndNoWaitWithoutEmbeddings) {
  StreamJoiner j(true, 1h, 4);
  const auto t0 = Clock::time_point{};
  for (int f = 0; f < 10; ++f) j.addDetections("cam0", frameOf(f, 1), t0);
  const auto out = j.release(t0);
  EXPECT_EQ(out.size(), 6u);  // all but max_pending released IoU-only
  EXPECT_EQ(j.stats().overflow, 6u);

  StreamJoiner plain(false, 1h);
  plain.addDetections("cam0", frameOf(0, 1), t0);
  const auto p = plain.release(t0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_FALSE(p[0].iou_only);
}

// full() is what the service's back-pressure reads: true from max_pending waiting frames of one
// stream on while its embeddings are still coming; false once a frame leaves, once the stream's
// embeddings have been silent for a whole wait (its re-ID is down: overflow takes over), and
// without embeddings to wait for.
TEST(StreamJoiner, FullAtMaxPendingWaitingFramesWhileTheirEmbeddingsCome) {
  StreamJoiner j(true, 10ms, 3);
  const auto t0 = Clock::time_point{};
  EXPECT_FALSE(j.full(t0));
  j.addDetections("cam0", frameOf(0, 1), t0);
  j.addDetections("cam0", frameOf(1, 1), t0);
  j.addDetections("cam1", frameOf(0, 1), t0);
  j.addDetections("cam1", frameOf(1, 1), t0);
  EXPECT_FALSE(j.full(t0)) << "four frames wait, but no stream has three";
  j.addDetections("cam0", frameOf(2, 1), t0);
  EXPECT_TRUE(j.full(t0));
  EXPECT_TRUE(j.release(t0).empty()) << "full is not overflow: nothing is forced out";
  EXPECT_EQ(j.stats().overflow, 0u);
  EXPECT_TRUE(j.full(t0 + 9ms)) << "the oldest frame has waited less than a wait";
  EXPECT_FALSE(j.full(t0 + 10ms)) << "no embeddings for a whole wait";
  j.addEmbeddings("cam0", 0, rows(1), t0 + 8ms);  // late, but they come: a wait from then
  EXPECT_TRUE(j.full(t0 + 17ms));
  EXPECT_FALSE(j.full(t0 + 18ms));
  EXPECT_EQ(numbersAndIouOnly(j.release(t0 + 8ms)), (Released{{0, false}}));
  EXPECT_FALSE(j.full(t0 + 8ms));

  StreamJoiner plain(false, 1h, 1);
  plain.addDetections("cam0", frameOf(0, 1), t0);
  plain.addDetections("cam0", frameOf(1, 1), t0);
  EXPECT_FALSE(plain.full(t0)) << "without embeddings every frame leaves at the next release";
}

// Embeddings come in frame order: frame 2's show that frame 1's will not come, so frame 1 leaves
// IoU-only at once (skipped), not at its deadline an hour later, and frame 2 follows joined. A
// frame whose embeddings are merely slow (3, with nothing later joined) still waits, and so it
// does when embeddings come for a frame that is not there (a far-off number).
TEST(StreamJoiner, AWaitingFrameLeavesOnceALaterFrameIsJoined) {
  StreamJoiner j(true, 1h);
  const auto t0 = Clock::time_point{};
  j.addDetections("cam0", frameOf(1, 1), t0);
  j.addDetections("cam0", frameOf(2, 1), t0);
  j.addDetections("cam0", frameOf(3, 1), t0);
  j.addDetections("cam1", frameOf(1, 1), t0);
  EXPECT_TRUE(j.release(t0).empty());
  j.addEmbeddings("cam0", 2, rows(1), t0);
  EXPECT_EQ(numbersAndIouOnly(j.release(t0)), (Released{{1, true}, {2, false}}));
  EXPECT_EQ(j.stats().skipped, 1u);
  EXPECT_EQ(j.stats().late, 0u);
  j.addEmbeddings("cam0", 1000000000000, rows(1), t0);
  EXPECT_TRUE(j.release(t0 + 1min).empty()) << "frame 3 and the other stream's frame 1 wait on";

  // Early embeddings count once joined: frame 5's came before frames 4 and 5.
  j.addEmbeddings("cam0", 5, rows(1), t0);
  EXPECT_TRUE(j.release(t0 + 1min).empty());
  j.addDetections("cam0", frameOf(4, 1), t0);
  j.addDetections("cam0", frameOf(5, 1), t0);
  EXPECT_EQ(numbersAndIouOnly(j.release(t0)), (Released{{3, true}, {4, true}, {5, false}}));
  EXPECT_EQ(j.stats().skipped, 3u);
}

// Embeddings of dimension 0 say "none for this frame": the frame leaves IoU-only at once
// (skipped), and a frame without detections, which needs none, leaves joined.
TEST(StreamJoiner, NoEmbeddingsForAFrameReleaseItAtOnce) {
  StreamJoiner j(true, 1h);
  const auto t0 = Clock::time_point{};
  j.addDetections("cam0", frameOf(1, 2), t0);
  j.addEmbeddings("cam0", 1, EmbeddingMatrix(0, 0), t0);
  j.addEmbeddings("cam0", 2, EmbeddingMatrix(0, 0), t0);  // before its frame
  j.addDetections("cam0", frameOf(2, 0), t0);
  EXPECT_EQ(numbersAndIouOnly(j.release(t0)), (Released{{1, true}, {2, false}}));
  EXPECT_EQ(j.stats().skipped, 1u);
  EXPECT_EQ(j.stats().joined, 1u);
  EXPECT_EQ(j.stats().mismatched_embeddings, 0u);
}

TEST(StreamJoinerRuns, EndingARunHandsOutTheWaitingFramesAndForgetsTheStream) {
  StreamJoiner j(true, 1h);
  const auto t0 = StreamJoiner::Clock::time_point{};
  j.addDetections("cam0", frameOf(1, 2), t0);
  j.addEmbeddings("cam0", 1, rows(2), t0);
  j.addDetections("cam0", frameOf(2, 1), t0);  // its embeddings never come
  j.addEmbeddings("cam0", 9, rows(1), t0);      // for a frame that never comes
  j.addDetections("cam1", frameOf(1, 1), t0);
  const auto out = j.endStream("cam0", false);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].frame.number, 1);
  EXPECT_FALSE(out[0].iou_only);
  EXPECT_EQ(out[1].frame.number, 2);
  EXPECT_TRUE(out[1].iou_only);
  EXPECT_EQ(j.stats().run_end, 1u);
  EXPECT_EQ(j.stats().stale_embeddings, 1u);
  EXPECT_EQ(j.streams(), 1u);  // cam1 only
  EXPECT_TRUE(j.endStream("cam9", false).empty());
  // The stream comes back: frame numbers from 1 again, nothing of the old run left.
  j.addDetections("cam0", frameOf(1, 1), t0);
  j.addEmbeddings("cam0", 1, rows(1), t0);
  const auto again = j.release(t0);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].stream, "cam0");
  EXPECT_FALSE(again[0].iou_only);
}

TEST(StreamJoinerRuns, ARestartKeepsTheNewRunsEmbeddingsThatCameFirst) {
  StreamJoiner j(true, 1h);
  const auto t0 = StreamJoiner::Clock::time_point{};
  EXPECT_EQ(runJoined(j, "cam0", 5, t0), 5u);
  // The publisher restarts: frame 0's embeddings come before the detections that show it.
  j.addEmbeddings("cam0", 0, rows(2), t0);
  EXPECT_EQ(j.stats().stale_embeddings, 1u);  // as far as anyone can tell yet
  EXPECT_TRUE(j.endStream("cam0", true).empty());
  j.addDetections("cam0", frameOf(0, 2), t0);
  const auto out = j.release(t0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].iou_only);
  EXPECT_EQ(out[0].frame.embeddings.rows(), 2);
  EXPECT_EQ(j.stats().stale_embeddings, 0u);  // it was the new run's
  // Without a restart they go with the stream.
  j.addEmbeddings("cam0", 0, rows(2), t0);
  EXPECT_TRUE(j.endStream("cam0", false).empty());
  EXPECT_EQ(j.streams(), 0u);
  EXPECT_EQ(j.stats().stale_embeddings, 1u);
}

// A restart back starts the skip rule afresh: the old run's stale embeddings (frames 8 and 9,
// kept for the new run) do not make the new run's first frames look skipped; they wait for
// their own embeddings as usual.
TEST(StreamJoinerRuns, ARestartDoesNotSkipTheNewRunsFrames) {
  StreamJoiner j(true, 1h);
  const auto t0 = StreamJoiner::Clock::time_point{};
  EXPECT_EQ(runJoined(j, "cam0", 10, t0), 10u);
  j.addEmbeddings("cam0", 8, rows(1), t0);  // late duplicates of the old run's
  j.addEmbeddings("cam0", 9, rows(1), t0);
  EXPECT_TRUE(j.endStream("cam0", true, 0).empty());
  j.addDetections("cam0", frameOf(0, 1), t0);
  j.addDetections("cam0", frameOf(1, 1), t0);
  EXPECT_TRUE(j.release(t0).empty()) << "frames 0 and 1 of the new run wait for their embeddings";
  j.addEmbeddings("cam0", 0, rows(1), t0);
  j.addEmbeddings("cam0", 1, rows(1), t0);
  EXPECT_EQ(numbersAndIouOnly(j.release(t0)), (Released{{0, false}, {1, false}}));
  EXPECT_EQ(j.stats().skipped, 0u);
}

// A run ends because a frame number jumped far ahead (the tracker treats it as a restart): that
// frame's embeddings came first, as early ones, and the next run keeps them; early ones for
// frames below the jump go with the old run (counted stale).
TEST(StreamJoinerRuns, AJumpKeepsTheEmbeddingsOfTheFrameThatStartsTheNextRun) {
  StreamJoiner j(true, 1h);
  const auto t0 = StreamJoiner::Clock::time_point{};
  EXPECT_EQ(runJoined(j, "cam0", 3, t0), 3u);
  constexpr std::int64_t kJump = 1000000000000;
  j.addEmbeddings("cam0", 7, rows(1), t0);  // its frame never comes
  j.addEmbeddings("cam0", kJump, rows(3), t0);
  EXPECT_TRUE(j.endStream("cam0", true, kJump).empty());
  EXPECT_EQ(j.stats().stale_embeddings, 1u);
  j.addDetections("cam0", frameOf(kJump, 3), t0);
  const auto out = j.release(t0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].iou_only);
  EXPECT_EQ(out[0].frame.embeddings.rows(), 3);
  // The stream after the jump goes back to its numbers: stale here, but a restart adopts them.
  j.addEmbeddings("cam0", 3, rows(1), t0);
  EXPECT_EQ(j.stats().stale_embeddings, 2u);
  EXPECT_TRUE(j.endStream("cam0", true).empty());
  j.addDetections("cam0", frameOf(3, 1), t0);
  const auto back = j.release(t0);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_FALSE(back[0].iou_only);
  EXPECT_EQ(j.stats().stale_embeddings, 1u);
}

}  // namespace
}  // namespace cort::service
