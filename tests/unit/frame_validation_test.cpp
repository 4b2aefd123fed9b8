// What the tracker refuses, and that a refused frame changes nothing: the box rule
// (box_check.hpp), the per-frame limits (frame_limits.hpp), the noise ranges, and a tracker that
// goes on after a refusal exactly as if the frame had never come.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/geometry/box_check.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/frame_limits.hpp"
#include "cort/tracker/frame_refused.hpp"
#include "cort/tracker/tracker.hpp"

namespace cort {
namespace {

const std::vector<std::string> kClasses = {"Car", "Pedestrian"};

TrackerConfig baseConfig() {
  TrackerConfig c;
  c.classes = kClasses;
  c.threads = 1;
  return c;
}

// The message of the FrameRefused `step` throws, with its reason; "" when nothing is thrown.
template <typename Step>
std::string refusal(Step step, FrameRefused::Reason expected_reason, std::int64_t expected_frame) {
  try {
    step();
  } catch (const FrameRefused& e) {
    EXPECT_EQ(e.reason(), expected_reason) << e.what();
    EXPECT_EQ(e.frame(), expected_frame) << e.what();
    return e.what();
  }
  return "";
}

void expectSameReports(const std::vector<TrackReport>& a, const std::vector<TrackReport>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id) << what;
    EXPECT_EQ(a[i].box, b[i].box) << what;  // bitwise: not one extra predict
    EXPECT_EQ(a[i].vx, b[i].vx) << what;
    EXPECT_EQ(a[i].state, b[i].state) << what;
    EXPECT_EQ(a[i].age, b[i].age) << what;
    EXPECT_EQ(a[i].hits, b[i].hits) << what;
    EXPECT_EQ(a[i].misses, b[i].misses) << what;
  }
}

TEST(BoxRule, NamesTheFieldAndTheProblem) {
  EXPECT_FALSE(findBoxProblem({0, 0, 10, 10}));
  EXPECT_FALSE(findBoxProblem({-1e9, -1e9, 1e9, 1e9}));  // the bounds themselves are boxes
  EXPECT_FALSE(findBoxProblem({5, 5, 5, 5}));             // zero size is legal
  const auto text = [](const Box& b) { return findBoxProblem(b)->describe("box"); };
  EXPECT_EQ(text({0, 0, 1e200, 10}), "box.x2 is 1e+200, outside [-1e+09, 1e+09]");
  EXPECT_EQ(text({0, -2e9, 10, 10}), "box.y1 is -2e+09, outside [-1e+09, 1e+09]");
  EXPECT_EQ(text({NAN, 0, 10, 10}), "box.x1 is NaN");
  EXPECT_EQ(text({0, 0, 10, INFINITY}), "box.y2 is infinite");
  EXPECT_EQ(text({10, 0, 0, 10}), "box has negative width");
  EXPECT_EQ(text({0, 10, 10, 0}), "box has negative height");
  EXPECT_EQ(findBoxProblem({0, 0, 1e200, 10})->kind, BoxProblem::Kind::OutOfRange);
  // Finiteness alone (a tracker's own predicted boxes), and the one rule behind Box::isValid().
  EXPECT_FALSE(findBoxProblem({0, 0, 1e200, 10}, std::numeric_limits<double>::max()));
  EXPECT_TRUE(findBoxProblem({0, 0, INFINITY, 10}, std::numeric_limits<double>::max()));
  EXPECT_FALSE((Box{0, 0, 1e200, 10}).isValid());
  EXPECT_TRUE((Box{0, 0, 1e9, 10}).isValid());
  EXPECT_EQ(*coordinateProblem(1e10), "is 1e+10, outside [-1e+09, 1e+09]");
  EXPECT_FALSE(coordinateProblem(-1e9));
}

// The case: a finite 1e200 box used to pass validation, the filters were predicted, and
// the frame failed with "cost(0, 4) is NaN"; every later frame then saw tracks predicted once too
// often. Now it is refused before anything is stepped: a tracker that was refused the frame and
// one that never saw it go on bit for bit the same.
TEST(FrameValidation, AHugeBoxIsRefusedWithItsFieldAndTheTracksStayAsTheyWere) {
  const TrackerConfig config = baseConfig();
  Tracker refused(config), reference(config);
  const auto frame = [](std::int64_t n) {
    const double s = 3.0 * static_cast<double>(n);
    Frame f;
    f.number = n;
    f.detections = {{0, 0.9f, {10 + s, 10, 50 + s, 40}},
                    {0, 0.9f, {200 + s, 10, 260 + s, 50}},
                    {1, 0.8f, {400 - s, 100, 420 - s, 160}}};
    return f;
  };
  for (std::int64_t n = 0; n < 9; ++n) {
    const FrameResult& a = refused.step(frame(n));
    const FrameResult& b = reference.step(frame(n));
    expectSameReports(a.tracks, b.tracks, "frame " + std::to_string(n));
  }
  ASSERT_EQ(refused.trackCount(), 3u);

  Frame bad = frame(9);
  bad.detections.push_back({0, 0.9f, {0, 0, 1e200, 10}});  // detection 3
  EXPECT_EQ(refusal([&] { refused.step(bad); }, FrameRefused::Reason::Invalid, 9),
            "frame 9, detection 3: box.x2 is 1e+200, outside [-1e+09, 1e+09]");
  Frame far_left = frame(9);
  far_left.detections[0].box.x1 = -1e300;
  EXPECT_EQ(refusal([&] { refused.step(far_left); }, FrameRefused::Reason::Invalid, 9),
            "frame 9, detection 0: box.x1 is -1e+300, outside [-1e+09, 1e+09]");
  EXPECT_EQ(refused.trackCount(), 3u);

  // The reference never saw frame 9: both see frame 10 after a one-frame gap, and from then on
  // every id, box, velocity and counter is the same (one extra predict would move every box).
  for (std::int64_t n = 10; n < 30; ++n) {
    const FrameResult& a = refused.step(frame(n));
    const FrameResult& b = reference.step(frame(n));
    expectSameReports(a.tracks, b.tracks, "frame " + std::to_string(n));
  }
}

TEST(FrameValidation, TheLastResultIsUntouchedByARefusal) {
  Tracker tracker(baseConfig());
  Frame f;
  f.number = 3;
  f.detections = {{0, 0.9f, {0, 0, 10, 10}}, {1, 0.9f, {50, 50, 60, 80}}};
  const FrameResult& result = tracker.step(f);
  const std::vector<TrackReport> copy = result.tracks;
  const std::int64_t frame = result.frame;
  Frame bad = f;
  bad.number = 4;
  bad.detections[1].score = NAN;
  EXPECT_EQ(refusal([&] { tracker.step(bad); }, FrameRefused::Reason::Invalid, 4),
            "frame 4, detection 1: score is not finite");
  // A service holds a pointer to the last result (its tracks end a run): still frame 3's.
  EXPECT_EQ(result.frame, frame);
  expectSameReports(result.tracks, copy, "last result");
}

TEST(FrameLimits, TooManyDetectionsAreRefusedWithTheCount) {
  TrackerConfig c = baseConfig();
  c.limits.max_detections = 5;
  Tracker tracker(c);
  Frame f;
  f.number = 12;
  for (int i = 0; i < 6; ++i) f.detections.push_back({0, 0.9f, {100.0 * i, 0, 100.0 * i + 20, 20}});
  EXPECT_EQ(refusal([&] { tracker.step(f); }, FrameRefused::Reason::OverLimit, 12),
            "frame 12: 6 detections, more than limits.max_detections (5)");
  EXPECT_EQ(tracker.trackCount(), 0u);
  f.detections.pop_back();
  EXPECT_EQ(tracker.step(f).tracks.size(), 5u);  // at the limit: tracked
}

TEST(FrameLimits, ACostMatrixOverTheLimitIsRefusedBeforeAnythingIsStepped) {
  TrackerConfig c = baseConfig();
  c.limits.max_cost_cells = 12;
  Tracker tracker(c), reference(c);
  const auto frame = [](std::int64_t n, int cars) {
    Frame f;
    f.number = n;
    for (int i = 0; i < cars; ++i) f.detections.push_back({0, 0.9f, {100.0 * i, 0, 100.0 * i + 20, 20}});
    f.detections.push_back({1, 0.9f, {0, 500, 10, 530}});  // Pedestrian: a group of its own
    return f;
  };
  tracker.step(frame(0, 4));
  reference.step(frame(0, 4));
  ASSERT_EQ(tracker.trackCount(), 5u);
  // 4 car tracks x 4 car detections = 16 cells > 12; the Pedestrian group (1 x 1) is within.
  EXPECT_EQ(refusal([&] { tracker.step(frame(1, 4)); }, FrameRefused::Reason::OverLimit, 1),
            "frame 1, class group Car: 4 tracks x 4 detections = 16 cost-matrix cells, more than "
            "limits.max_cost_cells (12)");
  // 4 x 3 = 12: at the limit. Nothing of frame 1 was stepped, not even the Pedestrian group.
  expectSameReports(tracker.step(frame(2, 3)).tracks, reference.step(frame(2, 3)).tracks, "frame 2");
}

TEST(FrameLimits, ThePaddedHungarianCountsItsSquare) {
  TrackerConfig c = baseConfig();
  applyMode(c, TrackerMode::Monolithic);
  c.limits.max_cost_cells = 24;
  Tracker tracker(c);
  Frame f;
  f.detections = {{0, 0.9f, {0, 0, 20, 20}}};
  tracker.step(f);
  f.number = 1;
  for (int i = 1; i < 5; ++i) f.detections.push_back({1, 0.9f, {100.0 * i, 0, 100.0 * i + 20, 20}});
  // One track x 5 detections, padded to 5 x 5.
  EXPECT_EQ(refusal([&] { tracker.step(f); }, FrameRefused::Reason::OverLimit, 1),
            "frame 1, class group all: 1 tracks x 5 detections = 25 cost-matrix cells (padded to a square), more "
            "than limits.max_cost_cells (24)");
  EXPECT_EQ(costMatrixCells(AssignmentKind::JonkerVolgenant, 1, 5), 5u);
  EXPECT_EQ(costMatrixCells(AssignmentKind::Hungarian, 1, 5), 25u);
  EXPECT_EQ(costMatrixCells(AssignmentKind::Hungarian, 0, 5), 0u);
  EXPECT_EQ(costMatrixCells(AssignmentKind::JonkerVolgenant, std::size_t{1} << 40, std::size_t{1} << 40),
            std::numeric_limits<std::uint64_t>::max());  // saturates
}

// The case: two frames of 100,000 detections made the tracker build a 100,000^2 cost
// matrix (std::bad_alloc). With the defaults the first frame is refused; with the detection limit
// raised, the second is, on its cost matrix, before it allocates anything.
TEST(FrameLimits, TwoFramesOfAHundredThousandDetectionsAreRefusedNotAllocated) {
  Frame f;
  for (int i = 0; i < 100000; ++i) {
    const double x = 30.0 * (i % 1000), y = 30.0 * (i / 1000);
    f.detections.push_back({0, 0.9f, {x, y, x + 20, y + 20}});
  }
  TrackerConfig c = baseConfig();
  {
    Tracker tracker(c);
    EXPECT_EQ(refusal([&] { tracker.step(f); }, FrameRefused::Reason::OverLimit, 0),
              "frame 0: 100000 detections, more than limits.max_detections (4096)");
  }
  c.limits.max_detections = 100000;
  Tracker tracker(c);
  tracker.step(f);  // no tracks yet: no cost matrix, 100,000 tentative tracks
  ASSERT_EQ(tracker.trackCount(), 100000u);
  f.number = 1;
  EXPECT_EQ(refusal([&] { tracker.step(f); }, FrameRefused::Reason::OverLimit, 1),
            "frame 1, class group Car: 100000 tracks x 100000 detections = 10000000000 cost-matrix cells, more "
            "than limits.max_cost_cells (4194304)");
  EXPECT_EQ(tracker.trackCount(), 100000u);
}

TEST(FrameLimits, AClassSolverRefusesOnItsOwn) {
  // A cort-solver steps a ClassSolver on frames from the network, with no Tracker in front.
  TrackerConfig c = baseConfig();
  c.limits.max_detections = 3;
  const ClassNames names(c.classes);
  const ClassGroups groups = makeClassGroups(c, names);
  ClassSolver solver(groups.groups()[0], groupConfig(c, groups.groups()[0]));  // Car
  Frame f;
  f.number = 5;
  f.detections = {{0, 0.9f, {0, 0, 10, 10}}, {1, 0.9f, {20, 0, 30, 10}}};
  EXPECT_EQ(refusal([&] { solver.step(f, {0, 1}); }, FrameRefused::Reason::Invalid, 5),
            "frame 5, detection 1: class id 1 is not in class group Car");
  f.detections = {{0, 0.9f, {0, 0, 10, 10}}, {0, 0.9f, {20, 0, 30, 10}}, {0, 0.9f, {40, 0, 50, 10}},
                  {0, 0.9f, {60, 0, 70, 10}}};
  EXPECT_EQ(refusal([&] { solver.step(f, {0, 1, 2, 3}); }, FrameRefused::Reason::OverLimit, 5),
            "frame 5: 4 detections, more than limits.max_detections (3)");
  EXPECT_EQ(solver.trackCount(), 0u);
  EXPECT_EQ(solver.step(f, {0, 1, 2}).size(), 3u);
}

TEST(NoiseRange, A1e300NoiseIsRefusedByValidation) {
  for (const char* key : {"motion.std_position", "motion.std_velocity", "motion.std_measurement"}) {
    TrackerConfig c = baseConfig();
    if (std::string(key) == "motion.std_position") c.motion.std_position = 1e300;
    if (std::string(key) == "motion.std_velocity") c.motion.std_velocity = 1e300;
    if (std::string(key) == "motion.std_measurement") c.motion.std_measurement = 1e300;
    try {
      Tracker tracker(c);
      ADD_FAILURE() << key << " = 1e300 accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), std::string(key) + " must be in [1e-06, 1000]");
    }
  }
  TrackerConfig tiny = baseConfig();
  tiny.motion.std_measurement = 1e-200;  // squared, it underflows to 0: a singular filter
  EXPECT_THROW(validate(tiny), std::invalid_argument);
}

// The bounds are enough: the most extreme boxes and noise they admit, dead-reckoned and matched
// again on every metric, give finite boxes and costs (the Tracker would throw on a NaN cost).
TEST(NoiseRange, TheExtremesTheRulesAdmitStayFinite) {
  const double m = kMaxBoxCoordinate;
  for (BoxMetric metric : {BoxMetric::Iou, BoxMetric::Giou, BoxMetric::Diou, BoxMetric::Ciou}) {
    for (double noise : {1e-6, 1000.0}) {
      TrackerConfig c = baseConfig();
      c.stage1.metric = metric;
      c.motion = {noise, noise, noise};
      c.lifecycle = {0, 200};
      c.reupdate_after_misses = true;
      c.stage1.max_cost = 2.0;
      Tracker tracker(c);
      std::int64_t n = 0;
      const auto step = [&](const std::vector<Detection>& detections) {
        Frame f;
        f.number = n++;
        f.detections = detections;
        const FrameResult& r = tracker.step(f);
        for (const TrackReport& t : r.tracks) {
          ASSERT_TRUE(std::isfinite(t.box.x1) && std::isfinite(t.box.y1) && std::isfinite(t.box.x2) &&
                      std::isfinite(t.box.y2) && std::isfinite(t.vx) && std::isfinite(t.vy))
              << "frame " << f.number << " noise " << noise;
        }
      };
      // Whole-range boxes, zero-size boxes at the corners, and jumps from one end to the other.
      step({{0, 1.0f, {-m, -m, m, m}}, {0, 1.0f, {m, m, m, m}}, {1, 1.0f, {-m, -m, -m, -m}}});
      step({{0, 1.0f, {m, m, m, m}}, {0, 1.0f, {-m, -m, m, m}}, {1, 1.0f, {m, -m, m, m}}});
      step({{0, 1.0f, {-m, -m, -m, -m}}, {1, 1.0f, {-m, m, -m, m}}});
      for (int k = 0; k < 150; ++k) step({});  // dead reckoning at the velocities those jumps gave
      step({{0, 1.0f, {-m, -m, m, m}}, {0, 1.0f, {m, m, m, m}}, {1, 1.0f, {-m, -m, -m, -m}}});
    }
  }
}

}  // namespace
}  // namespace cort
