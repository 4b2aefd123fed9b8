// Lifecycle scenarios checked frame by frame on one ClassSolver: appear, confirm, an occlusion
// bridged by dead reckoning, re-identification in stage 2 after a reappearance with no overlap,
// and deletion.

#include "cort/tracker/class_solver.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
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
    rebuild();
  }

  void rebuild() { solver = std::make_unique<ClassSolver>(ClassGroup{"car", {0}}, config); }

  // One frame of boxes with their scores, with an embedding per box when `features` is not empty.
  std::vector<TrackReport> stepScored(const std::vector<std::pair<Box, float>>& boxes,
                                      const std::vector<std::vector<float>>& features = {}) {
    Frame f;
    f.number = frame++;
    std::vector<int> indices;
    for (const auto& [b, score] : boxes) {
      indices.push_back(static_cast<int>(f.detections.size()));
      f.detections.push_back({0, score, b});
    }
    if (!features.empty()) {
      f.embeddings.resize(static_cast<Eigen::Index>(features.size()), kDim);
      for (std::size_t i = 0; i < features.size(); ++i) {
        for (int k = 0; k < kDim; ++k) f.embeddings(static_cast<Eigen::Index>(i), k) = features[i][static_cast<std::size_t>(k)];
      }
    }
    return solver->step(f, indices);
  }

  // One frame: boxes scoring 0.9, with an embedding per box when `features` is not empty.
  std::vector<TrackReport> step(const std::vector<Box>& boxes, const std::vector<std::vector<float>>& features = {}) {
    std::vector<std::pair<Box, float>> scored;
    for (const Box& b : boxes) scored.emplace_back(b, 0.9f);
    return stepScored(scored, features);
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

namespace cort {
namespace {

const TrackReport& reportOf(const std::vector<TrackReport>& reports, std::uint64_t id) {
  for (const TrackReport& r : reports) {
    if (r.id == id) return r;
  }
  throw std::runtime_error("no report of track " + std::to_string(id));
}

TEST(ClassSolverScenario, AConfidentBirthIsReportedEffectiveADoubtfulOneTentative) {
  Scenario s;
  s.config.lifecycle.confirm_score = 0.95;
  s.rebuild();
  const auto r = s.stepScored({{carAt(100), 0.97f}, {carAt(500), 0.9f}});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].state, TrackState::Effective);
  EXPECT_EQ(r[1].state, TrackState::Tentative);
}

TEST(ClassSolverScenario, BirthVelocityIsTheMedianOfTheEstablishedTracksMatchedInTheBirthFrame) {
  // Three cars pan right at 20, 30 and 25 px/frame (a turning camera); a fourth appears at
  // frame 6. With motion.birth_velocity it starts at the median of the three filters' velocities;
  // without, at rest. One established track is no consensus: then it starts at rest too.
  const auto run = [](bool birth_velocity, int established) {
    Scenario s;
    s.config.lifecycle = {/*in_patience=*/1, /*out_patience=*/5};
    s.config.stage1.max_cost = 1.0;
    s.config.birth_velocity = birth_velocity;
    s.rebuild();
    const double speed[] = {20, 30, 25};
    std::vector<TrackReport> r;
    for (int f = 0; f <= 6; ++f) {
      std::vector<std::pair<Box, float>> boxes;
      for (int k = 0; k < established; ++k) boxes.push_back({Box::fromXywh(100 + 200 * k + speed[k] * f, 100, 60, 40), 0.9f});
      if (f == 6) boxes.push_back({Box::fromXywh(1000, 300, 60, 40), 0.9f});
      r = s.stepScored(boxes);
    }
    EXPECT_EQ(r.size(), static_cast<std::size_t>(established + 1));
    std::vector<double> vx, vy;
    for (int k = 0; k < established; ++k) {
      EXPECT_GE(r[static_cast<std::size_t>(k)].hits, 3u);
      vx.push_back(r[static_cast<std::size_t>(k)].vx);
      vy.push_back(r[static_cast<std::size_t>(k)].vy);
    }
    std::sort(vx.begin(), vx.end());
    std::sort(vy.begin(), vy.end());
    const TrackReport& born = r.back();
    EXPECT_EQ(born.hits, 1u);
    return std::make_tuple(born.vx, born.vy, vx[vx.size() / 2], vy[vy.size() / 2]);
  };
  const auto [vx, vy, median_vx, median_vy] = run(true, 3);
  EXPECT_GT(median_vx, 10.0);  // the filters have picked up the pan
  EXPECT_DOUBLE_EQ(vx, median_vx);
  EXPECT_DOUBLE_EQ(vy, median_vy);
  const auto [off_vx, off_vy, m1, m2] = run(false, 3);
  EXPECT_EQ(off_vx, 0.0);
  EXPECT_EQ(off_vy, 0.0);
  const auto [lone_vx, lone_vy, m3, m4] = run(true, 1);
  EXPECT_EQ(lone_vx, 0.0);
  EXPECT_EQ(lone_vy, 0.0);
}

TEST(ClassSolverScenario, BirthVelocityKeepsANewTrackOfAPanningSceneOnItsObject) {
  // The camera starts to pan, 10 px/frame faster each frame up to 40 px/frame (half a car's
  // width), and the cars' filters follow. Then a new car appears: born at rest, its prediction is
  // left 40 px behind and fails the gate, so its next detection starts another track; born at
  // the scene's velocity, it keeps its object.
  const auto ids = [](bool birth_velocity) {
    Scenario s;
    s.config.lifecycle = {/*in_patience=*/0, /*out_patience=*/5};
    s.config.stage1.metric = BoxMetric::Iou;
    s.config.stage1.max_cost = 0.5;  // IoU > 0.5
    s.config.birth_velocity = birth_velocity;
    s.config.motion.std_velocity = 0.5;  // filters that learn a velocity from two detections
    s.rebuild();
    std::vector<std::uint64_t> newcomer;
    double pan = 0.0;
    for (int f = 0; f < 12; ++f) {
      pan += std::min(10.0 * f, 40.0);
      std::vector<std::pair<Box, float>> boxes;
      for (int k = 0; k < 3; ++k) boxes.push_back({Box::fromXywh(100 + 200 * k + pan, 100, 80, 40), 0.9f});
      if (f >= 9) boxes.push_back({Box::fromXywh(pan, 300, 80, 40), 0.9f});
      const auto r = s.stepScored(boxes);
      for (const TrackReport& t : r) {
        if (f < 9) {
          EXPECT_LE(t.id, 3u) << "frame " << f << ": the panning cars keep their tracks";
        }
        if (f >= 9 && t.detection_index == 3) newcomer.push_back(t.id);
      }
    }
    return newcomer;
  };
  const auto with = ids(true), without = ids(false);
  ASSERT_EQ(with.size(), 3u);
  EXPECT_EQ(with[0], with[1]);
  EXPECT_EQ(with[1], with[2]);
  ASSERT_EQ(without.size(), 3u);
  EXPECT_NE(without[0], without[1]);
}

TEST(ClassSolverScenario, RecoveryTentativeKeepsANewTrackOnALowScoringDetection) {
  // A new car (tentative, in_patience 2) is partly occluded in its second frame: its detection
  // scores 0.5, under detection.min_score. Recovery alone offers it only to effective tracks, so
  // the tentative track is deleted; with recovery.tentative it takes it and lives on.
  const auto second = [](bool tentative) {
    Scenario s;
    s.config.min_score = 0.8;
    s.config.recovery.enabled = true;
    s.config.recovery.min_score = 0.3;
    s.config.recovery.tentative = tentative;
    s.rebuild();
    s.stepScored({{carAt(100), 0.9f}});
    return reportOf(s.stepScored({{carAt(102), 0.5f}}), 1);
  };
  const TrackReport kept = second(true), lost = second(false);
  EXPECT_EQ(kept.state, TrackState::Tentative);
  EXPECT_EQ(kept.hits, 2u);
  EXPECT_EQ(kept.detection_index, 0);
  EXPECT_EQ(lost.state, TrackState::Deleted);
}

}  // namespace
}  // namespace cort
