#include "cort/offline/offline_track_buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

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

// ---- Streaming: the same rows as refining the whole sequence at once, in bounded memory -------

using Rows = std::vector<std::pair<std::int64_t, std::vector<TrackReport>>>;

// The refinement of a whole sequence as OfflineTrackBuffer did it before it streamed (every frame
// held until the end): the reference the streaming buffer must match row for row.
Rows refineWhole(const std::vector<FrameResult>& frames, const OfflineParams& offline, const OutputParams& output) {
  std::map<std::uint64_t, std::vector<std::pair<std::size_t, const TrackReport*>>> lives;
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (const TrackReport& r : frames[f].tracks) lives[r.id].emplace_back(f, &r);
  Rows out(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) out[f].first = frames[f].frame;
  const auto is_matched = [](const TrackReport& r) { return r.state == TrackState::Effective && r.misses == 0; };
  for (const auto& [id, life] : lives) {
    const bool confirmed = std::any_of(life.begin(), life.end(),
                                       [](const auto& e) { return e.second->state == TrackState::Effective; });
    std::uint32_t hits = 0;
    for (const auto& e : life) hits = std::max(hits, e.second->hits);
    if (hits < static_cast<std::uint32_t>(offline.min_track_hits)) continue;
    std::size_t last_match = life.size();
    for (std::size_t i = 0; i < life.size(); ++i) {
      const auto [f, r] = life[i];
      if (r->state == TrackState::Deleted) continue;
      if (r->state == TrackState::Tentative) {
        if (output.tentative || (offline.backfill_tentative && confirmed)) out[f].second.push_back(*r);
        continue;
      }
      if (is_matched(*r)) {
        if (offline.max_interpolation_gap > 0 && last_match < life.size() && i - last_match > 1 &&
            static_cast<int>(i - last_match - 1) <= offline.max_interpolation_gap) {
          const TrackReport& a = *life[last_match].second;
          const double span = static_cast<double>(i - last_match);
          for (std::size_t k = last_match + 1; k < i; ++k) {
            TrackReport filled = *life[k].second;
            const double w = static_cast<double>(k - last_match) / span;
            filled.box = {a.box.x1 + w * (r->box.x1 - a.box.x1), a.box.y1 + w * (r->box.y1 - a.box.y1),
                          a.box.x2 + w * (r->box.x2 - a.box.x2), a.box.y2 + w * (r->box.y2 - a.box.y2)};
            auto& rows = out[life[k].first].second;
            const std::uint64_t track_id = id;
            const auto it = std::find_if(rows.begin(), rows.end(), [&](const TrackReport& t) { return t.id == track_id; });
            if (it != rows.end()) {
              *it = filled;
            } else {
              rows.push_back(filled);
            }
          }
        }
        out[f].second.push_back(*r);
        last_match = i;
      } else if (output.dead_reckoned) {
        out[f].second.push_back(*r);
      }
    }
  }
  for (auto& [frame, rows] : out)
    std::sort(rows.begin(), rows.end(), [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
  return out;
}

// Tracks born at random, tentative until kConfirmHits hits (deleted after kInPatience misses in a
// row), then matched or missed at random until kOutPatience misses in a row delete them: the
// reports a tracker gives, as FrameResult promises them (every frame of a life, ending Deleted).
constexpr int kConfirmHits = 3, kInPatience = 1, kOutPatience = 6;

std::vector<FrameResult> randomReports(std::size_t frame_count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<TrackReport> live;
  std::uint64_t next_id = 1;
  std::vector<FrameResult> frames;
  for (std::size_t f = 0; f < frame_count; ++f) {
    FrameResult result;
    result.frame = static_cast<std::int64_t>(f) + 1;
    std::vector<TrackReport> next;
    for (TrackReport t : live) {
      ++t.age;
      // An object leaves the scene now and then (hits stop): lives stay short, tracks few.
      if (t.state == TrackState::Effective && unit(rng) < 0.03) t.vx = 1.0;  // vx marks "gone"
      const bool hit = t.vx == 0.0 && unit(rng) < (t.state == TrackState::Tentative ? 0.7 : 0.6);
      t.box = Box::fromXywh(t.box.x1 + 3.0 + unit(rng), t.box.y1 + unit(rng), 20, 40);
      if (hit) {
        ++t.hits;
        t.misses = 0;
        if (t.state == TrackState::Tentative && t.hits >= static_cast<std::uint32_t>(kConfirmHits))
          t.state = TrackState::Effective;
      } else {
        ++t.misses;
      }
      const int patience = t.state == TrackState::Tentative ? kInPatience : kOutPatience;
      if (t.misses > static_cast<std::uint32_t>(patience)) {
        t.state = TrackState::Deleted;
        result.tracks.push_back(t);  // reported once, Deleted, then gone
      } else {
        result.tracks.push_back(t);
        next.push_back(t);
      }
    }
    for (int b = 0; b < 2; ++b) {
      if (unit(rng) >= 0.3) continue;
      TrackReport t;
      t.id = next_id++;
      t.hits = 1;
      t.box = Box::fromXywh(100.0 * unit(rng), 50.0 * unit(rng), 20, 40);
      result.tracks.push_back(t);
      next.push_back(t);
    }
    std::sort(result.tracks.begin(), result.tracks.end(),
              [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
    live = std::move(next);
    frames.push_back(std::move(result));
  }
  return frames;
}

struct Streamed {
  Rows rows;
  std::size_t max_held = 0;
  std::uint64_t tracks = 0;
};

Streamed refineStreaming(const std::vector<FrameResult>& frames, const OfflineParams& offline,
                         const OutputParams& output) {
  OfflineTrackBuffer buffer(offline, output);
  Streamed s;
  for (const FrameResult& f : frames) {
    buffer.add(f);
    for (auto& rows : buffer.take()) s.rows.push_back(std::move(rows));
  }
  for (auto& rows : buffer.finish()) s.rows.push_back(std::move(rows));
  s.max_held = buffer.maxHeldFrames();
  s.tracks = buffer.reportedTracks();
  return s;
}

bool sameRows(const Rows& a, const Rows& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t f = 0; f < a.size(); ++f) {
    if (a[f].first != b[f].first || a[f].second.size() != b[f].second.size()) return false;
    for (std::size_t k = 0; k < a[f].second.size(); ++k) {
      const TrackReport &x = a[f].second[k], &y = b[f].second[k];
      if (x.id != y.id || x.state != y.state || x.misses != y.misses || x.box.x1 != y.box.x1 ||
          x.box.y1 != y.box.y1 || x.box.x2 != y.box.x2 || x.box.y2 != y.box.y2)
        return false;
    }
  }
  return true;
}

TEST(OfflineTrackBuffer, StreamingGivesTheRowsOfTheWholeSequence) {
  const std::vector<FrameResult> frames = randomReports(3000, 7);
  int compared = 0;
  for (bool backfill : {false, true})
    for (int gap : {0, 1, 3, 8})
      for (int min_hits : {0, 2, 5, 12})
        for (bool tentative : {false, true})
          for (bool dead_reckoned : {false, true}) {
            const OfflineParams offline{backfill, gap, min_hits};
            OutputParams output;
            output.tentative = tentative;
            output.dead_reckoned = dead_reckoned;
            const Rows whole = refineWhole(frames, offline, output);
            const Streamed streamed = refineStreaming(frames, offline, output);
            EXPECT_TRUE(sameRows(whole, streamed.rows))
                << "backfill " << backfill << " gap " << gap << " min_hits " << min_hits << " tentative "
                << tentative << " dead_reckoned " << dead_reckoned;
            std::set<std::uint64_t> ids;
            for (const auto& [frame, rows] : whole)
              for (const TrackReport& r : rows) ids.insert(r.id);
            EXPECT_EQ(streamed.tracks, ids.size());
            ++compared;
          }
  EXPECT_EQ(compared, 128);
}

TEST(OfflineTrackBuffer, HeldFramesStayBoundedOverALongSequence) {
  // 100,000 frames with every refinement on: the buffer holds what a track may still change. A
  // track reaches min_track_hits hits or ends within min_track_hits x (kOutPatience + 1) frames
  // of its birth (at most kOutPatience misses between two hits), and a gap closes within
  // max_interpolation_gap + 1 frames; the frame being added is held too.
  const int min_hits = 8, gap = 5;
  const std::vector<FrameResult> frames = randomReports(100000, 11);
  const Streamed streamed = refineStreaming(frames, {true, gap, min_hits}, OutputParams{});
  const std::size_t bound = static_cast<std::size_t>(min_hits * (kOutPatience + 1) + gap + 2);
  EXPECT_LE(streamed.max_held, bound);
  EXPECT_GT(streamed.max_held, 1u);  // something was held: the bound is not vacuous
  EXPECT_EQ(streamed.rows.size(), frames.size());
}

}  // namespace
}  // namespace cort
