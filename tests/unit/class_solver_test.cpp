// Lifecycle scenarios checked frame by frame on one ClassSolver: appear, confirm, an occlusion
// bridged by dead reckoning, re-identification in stage 2 after a reappearance with no overlap,
// and deletion.

#include "cort/tracker/class_solver.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace cort {
namespace {

constexpr int kDim = 4;

struct Scenario {
  TrackerConfig config;
  std::unique_ptr<ClassSolver> solver;
  std::int64_t frame = 0;

  Scenario() {
    config.classes = {"car"};
    config.lifecycle = {/*in_patience=*/2, /*out_patience=*/5};
    config.stage2.history = 3;
    solver = std::make_unique<ClassSolver>(ClassGroup{"car", {0}}, config);
  }

  // One frame: boxes, with an embedding per box when `features` is not empty.
  std::vector<TrackReport> step(const std::vector<Box>& boxes, const std::vector<std::vector<float>>& features = {}) {
    Frame f;
    f.number = frame++;
    std::vector<int> indices;
    for (const Box& b : boxes) {
      indices.push_back(static_cast<int>(f.detections.size()));
      f.detections.push_back({0, 0.9f, b});
    }
    if (!features.empty()) {
      f.embeddings.resize(static_cast<Eigen::Index>(features.size()), kDim);
      for (std::size_t i = 0; i < features.size(); ++i) {
        for (int k = 0; k < kDim; ++k) f.embeddings(static_cast<Eigen::Index>(i), k) = features[i][static_cast<std::size_t>(k)];
      }
    }
    return solver->step(f, indices);
  }
};

Box carAt(double x) { return Box::fromXywh(x, 100, 60, 40); }
const std::vector<float> kRed = {1, 0, 0, 0}, kBlue = {0, 1, 0, 0};

TEST(ClassSolverScenario, AppearConfirmOccludeReappearAndDelete) {
  Scenario s;
  // Frame 0: appears -> tentative track, local id 1.
  auto r = s.step({carAt(100)}, {kRed});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].id, 1u);
  EXPECT_EQ(r[0].state, TrackState::Tentative);
  EXPECT_EQ(r[0].age, 0u);
  EXPECT_EQ(r[0].detection_index, 0);

  // Frames 1, 2: matched in stage 1 while moving 10 px/frame; confirmed on the second match.
  r = s.step({carAt(110)}, {kRed});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].state, TrackState::Tentative);
  EXPECT_EQ(r[0].stage, MatchStage::Geometry);
  r = s.step({carAt(120)}, {kRed});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].state, TrackState::Effective);
  EXPECT_EQ(r[0].hits, 3u);
  for (int i = 3; i < 8; ++i) r = s.step({carAt(100 + 10.0 * i)}, {kRed});
  EXPECT_GT(r[0].vx, 5.0);  // the filter has picked up the motion

  // Frames 8, 9: occluded. The track dead-reckons forward and stays effective.
  const double last_cx = r[0].box.cx();
  r = s.step({});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].state, TrackState::Effective);
  EXPECT_EQ(r[0].misses, 1u);
  EXPECT_EQ(r[0].detection_index, -1);
  EXPECT_GT(r[0].box.cx(), last_cx + 5.0);
  r = s.step({});
  EXPECT_EQ(r[0].misses, 2u);

  // Frame 10: reappears where the prediction says -> same track, matched by geometry.
  r = s.step({carAt(200)}, {kRed});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].id, 1u);
  EXPECT_EQ(r[0].stage, MatchStage::Geometry);
  EXPECT_EQ(r[0].misses, 0u);

  // Frames 11..15: gone. Deleted at the fifth consecutive miss (out_patience = 5), reported
  // once as Deleted, then forgotten.
  for (int miss = 1; miss <= 4; ++miss) {
    r = s.step({});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].state, TrackState::Effective) << "miss " << miss;
  }
  r = s.step({});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].state, TrackState::Deleted);
  EXPECT_EQ(s.solver->trackCount(), 0u);
  EXPECT_TRUE(s.step({}).empty());
}

TEST(ClassSolverScenario, StageTwoReidentifiesAfterAReappearanceWithNoOverlap) {
  Scenario s;
  for (int i = 0; i < 4; ++i) s.step({carAt(100)}, {kRed});
  s.step({}, {});  // occluded for a frame
  // Reappears 600 px away (no IoU, CIoU far below the gate), next to a stranger in blue.
  auto r = s.step({carAt(900), carAt(700)}, {kBlue, kRed});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, 1u);
  EXPECT_EQ(r[0].stage, MatchStage::Appearance);
  EXPECT_EQ(r[0].detection_index, 1);  // the red one
  EXPECT_EQ(r[0].misses, 0u);
  EXPECT_EQ(r[1].id, 2u);  // the blue one starts a new track
  EXPECT_EQ(r[1].state, TrackState::Tentative);
}

TEST(ClassSolverScenario, WithoutEmbeddingsStageTwoIsSkipped) {
  Scenario s;
  for (int i = 0; i < 4; ++i) s.step({carAt(100)}, {kRed});
  auto r = s.step({carAt(700)});  // no embeddings this frame: IoU-only
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, 1u);
  EXPECT_EQ(r[0].misses, 1u);
  EXPECT_EQ(r[1].id, 2u);
  EXPECT_EQ(s.solver->timings().stage2_matches, 0);
}

TEST(ClassSolverScenario, StageTwoIgnoresTentativeTracksAndTheGate) {
  Scenario s;
  s.step({carAt(100)}, {kRed});  // tentative
  // Far away with the same appearance: a tentative track gets no stage 2, so it is deleted and
  // the detection starts a new track.
  auto r = s.step({carAt(800)}, {kRed});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].state, TrackState::Deleted);
  EXPECT_EQ(r[1].id, 2u);

  // An effective track does not take a far detection whose appearance is outside the gate.
  Scenario t;
  for (int i = 0; i < 4; ++i) t.step({carAt(100)}, {kRed});
  r = t.step({carAt(800)}, {kBlue});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].misses, 1u);
  EXPECT_EQ(r[1].id, 2u);
}

TEST(ClassSolverScenario, LowScoringDetectionsDoNotStartTracks) {
  Scenario s;
  s.config.init_score = 0.95;
  s.solver = std::make_unique<ClassSolver>(ClassGroup{"car", {0}}, s.config);
  EXPECT_TRUE(s.step({carAt(100)}).empty());  // score 0.9 < 0.95
}

TEST(ClassSolverScenario, CrowdedFrameMatchesEveryTrackToItsOwnDetection) {
  Scenario s;
  std::vector<Box> row;
  for (int i = 0; i < 12; ++i) row.push_back(carAt(70.0 * i));
  for (int f = 0; f < 5; ++f) {
    std::vector<Box> moved;
    for (const Box& b : row) moved.push_back(Box::fromXywh(b.x1 + 3.0 * f, b.y1, 60, 40));
    const auto r = s.step(moved);
    ASSERT_EQ(r.size(), 12u);
    for (std::size_t i = 0; i < r.size(); ++i) {
      EXPECT_EQ(r[i].id, i + 1) << "frame " << f;
      EXPECT_EQ(r[i].detection_index, static_cast<int>(i)) << "frame " << f;
    }
  }
}

}  // namespace
}  // namespace cort

namespace cort {
namespace {

TEST(ClassSolverScenario, ReupdateReplaysTheGapAsIfInterpolatedBoxesHadBeenSeen) {
  // A car speeds up from 5 to 15 px/frame while hidden for 4 frames. With the re-update, the
  // filter must end exactly where a filter that saw straight-line boxes through the gap ends;
  // without it, it ends somewhere else (it dead-reckoned at the old speed).
  const double before = 100 + 5 * 10, after = before + 15 * 5;
  auto run = [&](bool reupdate, bool show_gap) {
    Scenario s;
    s.config.reupdate_after_misses = reupdate;
    s.config.stage1.max_cost = 1.9;  // let the re-match happen despite the jump
    s.solver = std::make_unique<ClassSolver>(ClassGroup{"car", {0}}, s.config);
    for (int i = 1; i <= 10; ++i) s.step({carAt(100 + 5.0 * i)});
    for (int k = 1; k <= 4; ++k) {
      if (show_gap) {
        s.step({carAt(before + (after - before) * k / 5.0)});
      } else {
        s.step({});
      }
    }
    const auto r = s.step({carAt(after)});
    EXPECT_EQ(r.size(), 1u);
    return r[0];
  };
  const TrackReport replayed = run(true, false), seen = run(false, true), plain = run(false, false);
  EXPECT_NEAR(replayed.vx, seen.vx, 1e-9);
  EXPECT_NEAR(replayed.box.x1, seen.box.x1, 1e-9);
  EXPECT_NEAR(replayed.box.x2, seen.box.x2, 1e-9);
  EXPECT_GT(std::abs(plain.vx - seen.vx), 0.01) << "the re-update must make a difference";
}

}  // namespace
}  // namespace cort
