// Lazy re-ID in the core: Tracker::prepare + step, the presence mask, and the refresh rule.
#include "cort/tracker/lazy_reid.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "cort/synth/synthetic_scene.hpp"
#include "busy_scene.hpp"
#include "cort/tracker/tracker.hpp"

namespace cort {
namespace {

const std::vector<std::string>& kClasses = test_support::kBusyClasses;
using test_support::busyScene;

TrackerConfig baseConfig(int threads = 1, int min_pairs = 300) {
  TrackerConfig c;
  c.classes = kClasses;
  c.threads = threads;
  c.parallel_min_pairs = min_pairs;
  return c;
}

using Tracks = std::vector<std::vector<TrackReport>>;

void expectIdentical(const Tracks& a, const Tracks& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t f = 0; f < a.size(); ++f) {
    ASSERT_EQ(a[f].size(), b[f].size()) << "frame " << f;
    for (std::size_t i = 0; i < a[f].size(); ++i) {
      const TrackReport &x = a[f][i], &y = b[f][i];
      ASSERT_EQ(x.id, y.id) << "frame " << f;
      ASSERT_EQ(x.class_id, y.class_id) << "frame " << f;
      ASSERT_EQ(x.box, y.box) << "frame " << f;
      ASSERT_EQ(x.state, y.state) << "frame " << f;
      ASSERT_EQ(x.detection_index, y.detection_index) << "frame " << f;
      ASSERT_EQ(x.stage, y.stage) << "frame " << f;
      ASSERT_EQ(x.hits, y.hits) << "frame " << f;
      ASSERT_EQ(x.misses, y.misses) << "frame " << f;
    }
  }
}

Tracks eager(const TrackerConfig& c, const io::DetectionSequence& seq) {
  Tracker t(c);
  Tracks out;
  for (const Frame& f : seq.frames) out.push_back(t.step(f).tracks);
  return out;
}

// prepare(need) + step with every row present.
Tracks preparedWithEveryRow(const TrackerConfig& c, const io::DetectionSequence& seq, EmbeddingNeed need) {
  Tracker t(c);
  Tracks out;
  for (const Frame& f : seq.frames) {
    t.prepare(f, need);
    out.push_back(t.step(f).tracks);
  }
  return out;
}

// The lazy run: only the rows prepare() asks for are present; the others hold `absent_value`.
Tracks lazy(const TrackerConfig& c, const io::DetectionSequence& seq, int refresh, float absent_value,
         std::size_t* used_total = nullptr) {
  Tracker t(c);
  Tracks out;
  std::size_t used_sum = 0;
  for (const Frame& given : seq.frames) {
    // As over DDS: no embedding is there before prepare(); then only the asked-for rows are.
    Frame f = given;
    f.embeddings.setConstant(absent_value);
    const std::vector<int>& rows = t.prepare(f, embeddingNeed(f.number, refresh));
    for (int r : rows) f.embeddings.row(r) = given.embeddings.row(r);
    keepOnlyEmbeddings(f, rows);
    used_sum += rows.size();
    out.push_back(t.step(f).tracks);
  }
  if (used_total != nullptr) *used_total = used_sum;
  return out;
}

TEST(LazyReid, PrepareThenStepWithEveryRowPresentEqualsStep) {
  for (std::uint32_t seed : {3u, 11u}) {
    const auto scene = busyScene(seed);
    ASSERT_TRUE(scene.detections.frames.front().hasEmbeddings());
    const Tracks reference = eager(baseConfig(), scene.detections);
    for (int threads : {1, 2, 8}) {
      for (int min_pairs : {0, 300}) {
        SCOPED_TRACE("seed " + std::to_string(seed) + ", threads " + std::to_string(threads) + ", min pairs " +
                     std::to_string(min_pairs));
        for (auto need : {EmbeddingNeed::Unmatched, EmbeddingNeed::All})
          expectIdentical(reference, preparedWithEveryRow(baseConfig(threads, min_pairs), scene.detections, need));
      }
    }
  }
}

TEST(LazyReid, RefreshingEveryFrameEqualsEager) {
  const auto scene = busyScene(7);
  expectIdentical(eager(baseConfig(), scene.detections), lazy(baseConfig(), scene.detections, 1, 0.0f));
}

TEST(LazyReid, AbsentRowsAreNeverReadAndTheRunIsTheSameForAnyThreadCount) {
  const auto scene = busyScene(5, 200);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t used = 0;
  const Tracks reference = lazy(baseConfig(), scene.detections, 10, nan, &used);
  std::size_t all = 0;
  for (const Frame& f : scene.detections.frames) all += f.detections.size();
  EXPECT_LT(used, all / 2) << "lazy re-ID should ask for far fewer embeddings than there are detections";
  EXPECT_GT(used, 0u);
  expectIdentical(reference, lazy(baseConfig(), scene.detections, 10, 0.0f));
  expectIdentical(reference, lazy(baseConfig(), scene.detections, 10, 1e30f));
  for (int threads : {2, 8}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    expectIdentical(reference, lazy(baseConfig(threads, 0), scene.detections, 10, nan));
  }
}

TEST(LazyReid, RequestedIndicesAreTheDetectionsStageOneLeavesOpen) {
  TrackerConfig c;
  c.classes = {"Car", "Pedestrian"};
  c.lifecycle.in_patience = 0;  // effective at birth
  Tracker tracker(c);
  Frame f0;
  f0.number = 0;
  f0.detections = {{0, 0.9f, {0, 0, 40, 20}}, {0, 0.9f, {200, 0, 240, 20}}, {1, 0.9f, {400, 0, 410, 30}}};
  f0.embeddings = EmbeddingMatrix::Identity(3, 4);
  // No tracks yet: stage 1 leaves every detection open.
  EXPECT_EQ(tracker.prepare(f0), (std::vector<int>{0, 1, 2}));
  tracker.step(f0);

  Frame f1;
  f1.number = 1;
  // 0: a new pedestrian far from everything; 1: the first car, barely moved (stage 1);
  // 2: the second car jumped far (stage 1 cannot take it); 3: the pedestrian, barely moved.
  f1.detections = {{1, 0.9f, {600, 0, 610, 30}},
                   {0, 0.9f, {1, 0, 41, 20}},
                   {0, 0.9f, {700, 100, 740, 120}},
                   {1, 0.9f, {401, 0, 411, 30}}};
  const std::vector<int> open = tracker.prepare(f1);
  EXPECT_EQ(open, (std::vector<int>{0, 2}));
  // Refresh: every detection.
  EXPECT_THROW(tracker.prepare(f1), std::logic_error);  // prepared and not stepped
  f1.embeddings = EmbeddingMatrix::Zero(4, 4);
  f1.embeddings(2, 1) = 1.0f;  // the jumped car looks like car 2 did: stage 2 takes it
  keepOnlyEmbeddings(f1, open);
  f1.embeddings(1, 0) = std::numeric_limits<float>::quiet_NaN();  // absent: never read
  const FrameResult& r = tracker.step(f1);
  EXPECT_EQ(r.invalid_embeddings, 0);
  int appearance = 0;
  for (const TrackReport& t : r.tracks) {
    if (t.stage == MatchStage::Appearance) {
      ++appearance;
      EXPECT_EQ(t.detection_index, 2);
    }
  }
  EXPECT_EQ(appearance, 1);

  Frame f2 = f1;
  f2.number = 2;
  f2.embedded.clear();
  EXPECT_EQ(tracker.prepare(f2, EmbeddingNeed::All), (std::vector<int>{0, 1, 2, 3}));
  tracker.step(f2);
}

TEST(LazyReid, PrepareRefusesLikeStepAndChangesNothing) {
  const auto scene = busyScene(2, 60);
  const Tracks reference = eager(baseConfig(), scene.detections);
  Tracker t(baseConfig());
  Tracks out;
  for (const Frame& f : scene.detections.frames) {
    Frame bad = f;
    bad.detections.push_back({9, 0.9f, {0, 0, 10, 10}});  // no such class
    EXPECT_THROW(t.prepare(bad), FrameRefused);
    EXPECT_FALSE(t.prepared());
    t.prepare(f);
    out.push_back(t.step(f).tracks);
  }
  expectIdentical(reference, out);
}

TEST(LazyReid, AfterPrepareBadEmbeddingsAreAbsentNotRefused) {
  const auto scene = busyScene(4, 80);
  const Tracks reference = lazy(baseConfig(), scene.detections, 0, 0.0f);
  Tracker t(baseConfig());
  Tracks out;
  int invalid = 0;
  for (Frame f : scene.detections.frames) {
    const std::vector<int> rows = t.prepare(f);
    const bool spoil = !rows.empty() && f.number % 3 == 0;
    // Every row marked present but the asked-for rows alone finite: exactly the lazy frame.
    if (spoil) {
      f.embedded.clear();
      std::vector<char> asked(f.detections.size(), 0);
      for (int r : rows) asked[static_cast<std::size_t>(r)] = 1;
      for (std::size_t i = 0; i < f.detections.size(); ++i)
        if (!asked[i]) f.embeddings.row(static_cast<Eigen::Index>(i)).setConstant(INFINITY);
    } else {
      keepOnlyEmbeddings(f, rows);
    }
    const FrameResult& r = t.step(f);
    if (spoil) invalid += r.invalid_embeddings;
    out.push_back(r.tracks);
  }
  EXPECT_GT(invalid, 0);
  expectIdentical(reference, out);

  // A row count that does not fit: the frame goes on without embeddings.
  Tracker u(baseConfig());
  Frame f = scene.detections.frames.front();
  u.prepare(f);
  f.embeddings = EmbeddingMatrix::Ones(static_cast<Eigen::Index>(f.detections.size()) + 1, 3);
  EXPECT_NO_THROW(u.step(f));
  f.number = 5;
  EXPECT_THROW(u.step(f), std::invalid_argument);  // unprepared: refused as ever
  Frame g = scene.detections.frames.front();
  g.number = 6;
  u.prepare(g);
  g.number = 7;
  EXPECT_THROW(u.step(g), std::logic_error);
}

TEST(LazyReid, AGroupWithoutStageTwoAsksForNothing) {
  const auto scene = busyScene(6, 30);
  TrackerConfig c = baseConfig();
  applyMode(c, TrackerMode::IouOnly);
  Tracker t(c);
  for (const Frame& f : scene.detections.frames) {
    EXPECT_TRUE(t.prepare(f, EmbeddingNeed::All).empty());
    t.step(f);
  }
}

TEST(LazyReid, RefreshFramesAreMultiplesOfThePeriod) {
  EXPECT_TRUE(isRefreshFrame(0, 5));
  EXPECT_FALSE(isRefreshFrame(4, 5));
  EXPECT_TRUE(isRefreshFrame(10, 5));
  EXPECT_FALSE(isRefreshFrame(10, 0));
  EXPECT_TRUE(isRefreshFrame(7, 1));
  EXPECT_EQ(embeddingNeed(10, 5), EmbeddingNeed::All);
  EXPECT_EQ(embeddingNeed(11, 5), EmbeddingNeed::Unmatched);
}

}  // namespace
}  // namespace cort
