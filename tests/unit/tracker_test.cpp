#include "cort/tracker/tracker.hpp"

#include <algorithm>
#include <memory>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/class_solver.hpp"
#include "busy_scene.hpp"

namespace cort {
namespace {

const std::vector<std::string>& kClasses = test_support::kBusyClasses;
using test_support::busyScene;

TrackerConfig baseConfig() {
  TrackerConfig c;
  c.classes = kClasses;
  return c;
}

std::vector<std::vector<TrackReport>> run(const TrackerConfig& config, const io::DetectionSequence& seq) {
  Tracker tracker(config);
  std::vector<std::vector<TrackReport>> out;
  for (const Frame& f : seq.frames) out.push_back(tracker.step(f).tracks);
  return out;
}

void expectIdentical(const std::vector<std::vector<TrackReport>>& a, const std::vector<std::vector<TrackReport>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t f = 0; f < a.size(); ++f) {
    ASSERT_EQ(a[f].size(), b[f].size()) << "frame " << f;
    for (std::size_t i = 0; i < a[f].size(); ++i) {
      const TrackReport &x = a[f][i], &y = b[f][i];
      ASSERT_EQ(x.id, y.id) << "frame " << f;
      ASSERT_EQ(x.class_id, y.class_id) << "frame " << f;
      ASSERT_EQ(x.box, y.box) << "frame " << f;  // bitwise: same arithmetic in the same order
      ASSERT_EQ(x.state, y.state) << "frame " << f;
      ASSERT_EQ(x.detection_index, y.detection_index) << "frame " << f;
      ASSERT_EQ(x.stage, y.stage) << "frame " << f;
    }
  }
}

TEST(Tracker, OutputIsIdenticalForAnyThreadCount) {
  const auto scene = busyScene(11);
  for (auto mode : {TrackerMode::Cort, TrackerMode::Monolithic, TrackerMode::IouOnly}) {
    TrackerConfig c = baseConfig();
    applyMode(c, mode);
    c.threads = 1;
    const auto one = run(c, scene.detections);
    for (int threads : {2, 3, 8}) {
      for (int min_pairs : {0, 300}) {  // 0: every frame goes through the pool
        c.threads = threads;
        c.parallel_min_pairs = min_pairs;
        SCOPED_TRACE(std::string(toString(mode)) + ", threads " + std::to_string(threads) + ", min pairs " +
                     std::to_string(min_pairs));
        expectIdentical(one, run(c, scene.detections));
      }
    }
  }
}

TEST(Tracker, IdsAreUniqueAcrossClassesAndNeverReused) {
  const auto scene = busyScene(5, 300);
  Tracker tracker(baseConfig());
  std::set<std::uint64_t> deleted;
  std::uint64_t max_id = 0;
  for (const Frame& f : scene.detections.frames) {
    const FrameResult& r = tracker.step(f);
    std::set<std::uint64_t> ids;
    for (const TrackReport& t : r.tracks) {
      EXPECT_TRUE(ids.insert(t.id).second) << "id " << t.id << " twice in frame " << f.number;
      EXPECT_EQ(deleted.count(t.id), 0u) << "id " << t.id << " came back after deletion";
      if (t.state == TrackState::Deleted) deleted.insert(t.id);
      if (t.age == 0) {
        EXPECT_GT(t.id, max_id) << "a new track must get a fresh id";
      }
      max_id = std::max(max_id, t.id);
    }
    for (std::size_t i = 1; i < r.tracks.size(); ++i) EXPECT_LT(r.tracks[i - 1].id, r.tracks[i].id);
  }
  EXPECT_GT(max_id, 20u);
  EXPECT_GT(deleted.size(), 5u);
}

TEST(Tracker, IdsStartAtOneAndFollowGroupThenDetectionOrder) {
  TrackerConfig c = baseConfig();
  Tracker tracker(c);
  Frame f;
  f.detections = {{2, 0.9f, {0, 0, 10, 30}}, {0, 0.9f, {100, 0, 150, 30}}, {2, 0.9f, {200, 0, 210, 30}}};
  const auto& r = tracker.step(f);
  ASSERT_EQ(r.tracks.size(), 3u);
  // Group Car (class 0) first: its detection is index 1 -> id 1; then Pedestrian: 0 -> 2, 2 -> 3.
  EXPECT_EQ(r.tracks[0].detection_index, 1);
  EXPECT_EQ(r.tracks[1].detection_index, 0);
  EXPECT_EQ(r.tracks[2].detection_index, 2);
}

// One object: a car, then called a van for a frame, then a car again.
std::vector<Frame> flickeringCar() {
  std::vector<Frame> frames;
  for (int i = 0; i < 8; ++i) {
    Frame f;
    f.number = i;
    const ClassId cls = (i == 4) ? 1 : 0;
    f.detections.push_back({cls, 0.9f, Box::fromXywh(100 + 5.0 * i, 100, 80, 50)});
    frames.push_back(f);
  }
  return frames;
}

TEST(Tracker, ClassFlickerBreaksAPerClassTrackButNotAGroupedOne) {
  TrackerConfig per_class = baseConfig();
  per_class.lifecycle.in_patience = 1;
  Tracker split(per_class);
  TrackerConfig grouped = per_class;
  grouped.groups = {{"vehicles", {"Car", "Van"}}};
  Tracker joined(grouped);

  std::set<std::uint64_t> split_ids, joined_ids;
  for (const Frame& f : flickeringCar()) {
    for (const auto& t : split.step(f).tracks) {
      if (t.detection_index >= 0) split_ids.insert(t.id);
    }
    for (const auto& t : joined.step(f).tracks) {
      if (t.detection_index >= 0) {
        joined_ids.insert(t.id);
        EXPECT_EQ(t.class_id, 0) << "the vote keeps reporting Car in frame " << f.number;
      }
    }
  }
  EXPECT_EQ(joined_ids.size(), 1u);
  EXPECT_GE(split_ids.size(), 2u);
}

TEST(Tracker, MonolithicMatchesAcrossClassesPerClassDoesNot) {
  TrackerConfig c = baseConfig();
  c.lifecycle.in_patience = 0;
  Frame a, b;
  a.number = 0;
  a.detections = {{0, 0.9f, {100, 100, 150, 200}}};  // a car ...
  b.number = 1;
  b.detections = {{2, 0.9f, {100, 100, 150, 200}}};  // ... then a pedestrian in the same place
  Tracker cort(c);
  cort.step(a);
  EXPECT_EQ(cort.step(b).tracks.size(), 2u);  // car coasting + new pedestrian
  applyMode(c, TrackerMode::Monolithic);
  Tracker mono(c);
  mono.step(a);
  EXPECT_EQ(mono.step(b).tracks.size(), 1u);  // one matrix: the car track takes it
}

TEST(Tracker, RejectsBadFramesNamingFrameAndDetection) {
  Tracker tracker(baseConfig());
  Frame f;
  f.number = 42;
  f.detections = {{0, 0.9f, {0, 0, 10, 10}}, {9, 0.9f, {0, 0, 10, 10}}};
  try {
    tracker.step(f);
    FAIL() << "unknown class accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 42, detection 1"), std::string::npos) << e.what();
  }
  f.detections = {{0, 0.9f, {0, 0, NAN, 10}}};
  EXPECT_THROW(tracker.step(f), std::invalid_argument);
  f.detections = {{0, 0.9f, {10, 0, 0, 10}}};  // negative width
  EXPECT_THROW(tracker.step(f), std::invalid_argument);
  f.detections = {{0, NAN, {0, 0, 10, 10}}};
  EXPECT_THROW(tracker.step(f), std::invalid_argument);
  f.detections = {{0, 0.9f, {0, 0, 10, 10}}};
  f.embeddings = EmbeddingMatrix::Ones(2, 4);  // two embeddings, one detection
  EXPECT_THROW(tracker.step(f), std::invalid_argument);
  f.embeddings = EmbeddingMatrix::Ones(1, 4);
  f.embeddings(0, 2) = NAN;
  EXPECT_THROW(tracker.step(f), std::invalid_argument);
  f.embeddings.resize(0, 0);
  EXPECT_NO_THROW(tracker.step(f));  // and it is still usable
}

TEST(Tracker, MinScoreDetectionsAreCountedNotTracked) {
  TrackerConfig c = baseConfig();
  c.min_score = 0.5;
  Tracker tracker(c);
  Frame f;
  f.detections = {{0, 0.4f, {0, 0, 10, 10}}, {0, 0.6f, {50, 0, 60, 10}}};
  const auto& r = tracker.step(f);
  EXPECT_EQ(r.ignored_detections, 1);
  ASSERT_EQ(r.tracks.size(), 1u);
  EXPECT_EQ(r.tracks[0].detection_index, 1);
}

TEST(Tracker, MemoryStaysBoundedOverALongRun) {
  // 3000 frames with objects constantly entering and leaving: the live track count must not
  // grow with time (nothing keeps deleted tracks).
  synth::SceneSpec spec;
  spec.objects_per_class = {5, 0, 4, 2};
  spec.frames = 3000;
  spec.embedding_dim = 8;
  spec.seed = 3;
  const auto scene = synth::generateScene(spec, ClassNames(kClasses));
  Tracker tracker(baseConfig());
  std::size_t peak_first = 0, peak_last = 0;
  for (const Frame& f : scene.detections.frames) {
    tracker.step(f);
    if (f.number < 500) peak_first = std::max(peak_first, tracker.trackCount());
    if (f.number >= 2500) peak_last = std::max(peak_last, tracker.trackCount());
  }
  EXPECT_GT(peak_first, 0u);
  EXPECT_LE(peak_last, peak_first + 10) << "live tracks grew from " << peak_first << " to " << peak_last;
}

TEST(Tracker, ReportRules) {
  OutputParams out;
  TrackReport t;
  t.state = TrackState::Tentative;
  EXPECT_FALSE(isReported(t, out));
  t.state = TrackState::Effective;
  EXPECT_TRUE(isReported(t, out));
  t.misses = 2;
  EXPECT_FALSE(isReported(t, out));
  out.dead_reckoned = true;
  EXPECT_TRUE(isReported(t, out));
  t.state = TrackState::Deleted;
  EXPECT_FALSE(isReported(t, out));
  out.tentative = true;
  t.state = TrackState::Tentative;
  EXPECT_TRUE(isReported(t, out));
}

}  // namespace
}  // namespace cort

namespace cort {
namespace {

TEST(Tracker, LowScoreRecoveryKeepsTracksButStartsNone) {
  TrackerConfig c = baseConfig();
  c.min_score = 0.5;
  c.recovery.enabled = true;
  c.recovery.min_score = 0.1;
  Tracker tracker(c);
  Frame f;
  for (int i = 0; i < 4; ++i) {
    f.number = i;
    f.detections = {{0, 0.9f, Box::fromXywh(100 + 2.0 * i, 100, 80, 50)}};
    tracker.step(f);
  }
  f.number = 4;
  f.detections = {{0, 0.3f, Box::fromXywh(108, 100, 80, 50)},   // the car, half hidden
                  {0, 0.3f, Box::fromXywh(600, 100, 80, 50)},   // clutter
                  {0, 0.05f, Box::fromXywh(900, 100, 80, 50)}};  // below recovery.min_score
  const auto& r = tracker.step(f);
  EXPECT_EQ(r.ignored_detections, 1);
  ASSERT_EQ(r.tracks.size(), 1u);
  EXPECT_EQ(r.tracks[0].id, 1u);
  EXPECT_EQ(r.tracks[0].detection_index, 0);
  EXPECT_EQ(r.tracks[0].misses, 0u);

  c.recovery.enabled = false;  // without recovery the car misses and nothing else happens
  Tracker plain(c);
  for (int i = 0; i < 4; ++i) {
    Frame g;
    g.number = i;
    g.detections = {{0, 0.9f, Box::fromXywh(100 + 2.0 * i, 100, 80, 50)}};
    plain.step(g);
  }
  const auto& p = plain.step(f);
  ASSERT_EQ(p.tracks.size(), 1u);
  EXPECT_EQ(p.tracks[0].misses, 1u);
  EXPECT_EQ(p.ignored_detections, 3);
}

}  // namespace
}  // namespace cort

namespace cort {
namespace {

TEST(Tracker, ReplacingAGroupSolverEndsItsTracksAndGivesTheNewOnesNewIds) {
  const auto scene = busyScene(12, 60);
  TrackerConfig c = baseConfig();
  c.lifecycle.in_patience = 0;
  Tracker tracker(c);
  std::set<std::uint64_t> cars;  // live Car-group ids before the switch
  std::uint64_t max_id = 0;
  for (std::size_t f = 0; f < 30; ++f) {
    cars.clear();
    for (const TrackReport& t : tracker.step(scene.detections.frames[f]).tracks) {
      max_id = std::max(max_id, t.id);
      if (t.state != TrackState::Deleted && tracker.groups().groupOf(t.class_id) == 0) cars.insert(t.id);
    }
  }
  ASSERT_GT(cars.size(), 2u);
  tracker.replaceGroupSolver(0, tracker.makeLocalSolver(0));
  std::set<std::uint64_t> ended;
  for (const TrackReport& t : tracker.step(scene.detections.frames[30]).tracks) {
    if (tracker.groups().groupOf(t.class_id) != 0) continue;
    if (cars.count(t.id) != 0) {
      EXPECT_EQ(t.state, TrackState::Deleted) << "id " << t.id;
      ended.insert(t.id);
    } else {
      EXPECT_GT(t.id, max_id) << "the new solver's track " << t.id << " must get a new id";
      EXPECT_EQ(t.age, 0u);
    }
  }
  EXPECT_EQ(ended, cars) << "every Car track of the old solver is reported Deleted, once";
  for (const TrackReport& t : tracker.step(scene.detections.frames[31]).tracks) EXPECT_EQ(cars.count(t.id), 0u);
}

// A group solver that breaks the ascending-local-id rule, as a buggy remote backend might: it
// reports its ClassSolver's tracks from right to left (by box), an order that changes as the
// objects cross.
class ShuffledReports final : public GroupSolver {
 public:
  explicit ShuffledReports(std::unique_ptr<ClassSolver> solver) : solver_(std::move(solver)) {}
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override {
    reports_ = solver_->step(frame, detections);
    std::sort(reports_.begin(), reports_.end(), [](const TrackReport& a, const TrackReport& b) {
      return a.box.x1 > b.box.x1 || (a.box.x1 == b.box.x1 && a.id < b.id);
    });
    return reports_;
  }
  std::size_t trackCount() const override { return solver_->trackCount(); }
  const StageTimings& timings() const override { return solver_->timings(); }

 private:
  std::unique_ptr<ClassSolver> solver_;
  std::vector<TrackReport> reports_;
};

TEST(Tracker, TracksComeSortedByIdWhateverOrderAGroupReportsIn) {
  // The merge of the groups' reports relies on each group's run being sorted already; a run
  // that is not must still give the frame's tracks in ascending id, none lost or repeated.
  const auto scene = busyScene(13, 40);
  TrackerConfig c = baseConfig();
  c.lifecycle.in_patience = 0;
  Tracker plain(c), shuffled(c);
  shuffled.replaceGroupSolver(0, std::make_unique<ShuffledReports>(shuffled.makeLocalSolver(0)));
  std::size_t merged_groups = 0;
  for (const Frame& f : scene.detections.frames) {
    const std::vector<TrackReport> expected = plain.step(f).tracks;
    const std::vector<TrackReport>& got = shuffled.step(f).tracks;
    ASSERT_TRUE(std::is_sorted(expected.begin(), expected.end(),
                               [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; }))
        << "frame " << f.number;
    ASSERT_TRUE(std::is_sorted(got.begin(), got.end(),
                               [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; }))
        << "frame " << f.number;
    ASSERT_EQ(got.size(), expected.size()) << "frame " << f.number;
    std::set<std::uint64_t> ids;
    std::set<ClassId> classes;
    for (const TrackReport& t : got) {
      ids.insert(t.id);
      classes.insert(t.class_id);
    }
    EXPECT_EQ(ids.size(), got.size()) << "frame " << f.number << ": an id repeated";
    if (classes.size() > 1) ++merged_groups;
  }
  EXPECT_GT(merged_groups, 10u) << "the scene must give frames with tracks of several groups to merge";
}

}  // namespace
}  // namespace cort
