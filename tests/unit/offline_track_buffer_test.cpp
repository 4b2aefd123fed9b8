#include "cort/offline/offline_track_buffer.hpp"

#include <gtest/gtest.h>

namespace cort {
namespace {

TrackReport report(std::uint64_t id, TrackState state, std::uint32_t misses, double x) {
  TrackReport r;
  r.id = id;
  r.state = state;
  r.misses = misses;
  r.box = Box::fromXywh(x, 0, 10, 10);
  return r;
}

FrameResult frame(std::int64_t n, std::vector<TrackReport> tracks) {
  FrameResult f;
  f.frame = n;
  f.tracks = std::move(tracks);
  return f;
}

// Track 1: tentative for 2 frames, confirmed, missed 2 frames, matched again, then missed 5
// and deleted. Track 2: tentative once, then deleted (never confirmed).
std::vector<FrameResult> sequence() {
  using S = TrackState;
  std::vector<FrameResult> seq;
  seq.push_back(frame(0, {report(1, S::Tentative, 0, 0), report(2, S::Tentative, 0, 100)}));
  seq.push_back(frame(1, {report(1, S::Tentative, 0, 10), report(2, S::Deleted, 1, 100)}));
  seq.push_back(frame(2, {report(1, S::Effective, 0, 20)}));
  seq.push_back(frame(3, {report(1, S::Effective, 1, 31)}));  // dead reckoning
  seq.push_back(frame(4, {report(1, S::Effective, 2, 42)}));
  seq.push_back(frame(5, {report(1, S::Effective, 0, 50)}));
  for (int k = 1; k <= 4; ++k) seq.push_back(frame(5 + k, {report(1, S::Effective, static_cast<std::uint32_t>(k), 50 + 10.0 * k)}));
  seq.push_back(frame(10, {report(1, S::Deleted, 5, 100)}));
  return seq;
}

std::vector<std::pair<std::int64_t, std::vector<TrackReport>>> refine(const OfflineParams& p, const OutputParams& o = {}) {
  OfflineTrackBuffer buffer(p, o);
  for (const auto& f : sequence()) buffer.add(f);
  return buffer.finish();
}

TEST(OfflineTrackBuffer, BackfillsTentativeFramesOfConfirmedTracksOnly) {
  const auto out = refine({true, 0});
  ASSERT_EQ(out.size(), 11u);
  ASSERT_EQ(out[0].second.size(), 1u);  // track 2 never confirmed: not backfilled
  EXPECT_EQ(out[0].second[0].id, 1u);
  ASSERT_EQ(out[1].second.size(), 1u);
  EXPECT_TRUE(out[3].second.empty());  // gaps stay empty without interpolation
}

TEST(OfflineTrackBuffer, InterpolatesShortGapsBetweenMatches) {
  const auto out = refine({false, 2});
  EXPECT_TRUE(out[0].second.empty());  // no backfill
  ASSERT_EQ(out[3].second.size(), 1u);
  ASSERT_EQ(out[4].second.size(), 1u);
  EXPECT_DOUBLE_EQ(out[3].second[0].box.x1, 20 + 30.0 / 3);  // straight line 20 -> 50
  EXPECT_DOUBLE_EQ(out[4].second[0].box.x1, 20 + 60.0 / 3);
  for (int f = 6; f <= 10; ++f) EXPECT_TRUE(out[static_cast<std::size_t>(f)].second.empty()) << f;  // never closed
}

TEST(OfflineTrackBuffer, GapLongerThanTheLimitIsNotFilled) {
  const auto out = refine({false, 1});
  EXPECT_TRUE(out[3].second.empty());
  EXPECT_TRUE(out[4].second.empty());
}

TEST(OfflineTrackBuffer, InterpolationReplacesDeadReckonedRows) {
  OutputParams o;
  o.dead_reckoned = true;
  const auto out = refine({false, 2}, o);
  ASSERT_EQ(out[3].second.size(), 1u);
  EXPECT_DOUBLE_EQ(out[3].second[0].box.x1, 30.0);  // interpolated, not the predicted 31
  ASSERT_EQ(out[7].second.size(), 1u);  // an open-ended gap keeps its dead-reckoned rows
  EXPECT_DOUBLE_EQ(out[7].second[0].box.x1, 70.0);
  EXPECT_TRUE(out[10].second.empty());  // deleted
}

TEST(OfflineTrackBuffer, DropsTracksWithTooFewHits) {
  // Every report of track 1 says 3 hits: a limit of 4 drops it whole, 3 keeps it.
  for (int limit : {4, 3}) {
    OfflineTrackBuffer buffer({false, 0, limit}, OutputParams{});
    for (auto f : sequence()) {
      for (auto& t : f.tracks) t.hits = 3;
      buffer.add(f);
    }
    EXPECT_EQ(buffer.finish()[2].second.size(), limit == 4 ? 0u : 1u) << limit;
  }
}

}  // namespace
}  // namespace cort
