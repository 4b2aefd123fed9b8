// Frame gaps: a sequence with missing frame numbers gives exactly the tracks of the same sequence
// with those frames present and empty (ClassSolver steps the missing frames as empty ones), in a
// ClassSolver and through the Tracker for any thread count. Tracks the gap deleted are reported
// Deleted in the next frame; a long gap ends every track in at most out_patience steps.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/tracker.hpp"
#include "unit/track_report_checks.hpp"

namespace cort {
namespace {

using testing::expectSameReports;

const std::vector<std::string> kClasses = {"Car", "Van", "Pedestrian", "Cyclist"};
constexpr int kOutPatience = 6;

TrackerConfig gapConfig(bool reupdate) {
  TrackerConfig c;
  c.classes = kClasses;
  c.lifecycle = {/*in_patience=*/1, kOutPatience};
  c.reupdate_after_misses = reupdate;
  c.output.dead_reckoned = true;
  return c;
}

synth::Scene scene(std::uint32_t seed) {
  synth::SceneSpec spec;
  spec.objects_per_class = {6, 2, 5, 3};
  spec.frames = 160;
  spec.seed = seed;
  return synth::generateScene(spec, ClassNames(kClasses));
}

// Missing frame numbers: short gaps, one of exactly out_patience - 1 frames, and one longer than
// out_patience (every track ends in it).
bool missing(std::int64_t n) {
  return (n >= 10 && n <= 12) || n == 30 || (n >= 50 && n < 50 + kOutPatience - 1) || (n >= 90 && n <= 90 + kOutPatience + 4) ||
         n == 140 || n == 141;
}

// The frames without the missing ones, and all frames with the missing ones empty.
std::vector<Frame> withGaps(const std::vector<Frame>& frames) {
  std::vector<Frame> out;
  for (const Frame& f : frames)
    if (!missing(f.number)) out.push_back(f);
  return out;
}
std::vector<Frame> padded(const std::vector<Frame>& frames) {
  std::vector<Frame> out = frames;
  for (Frame& f : out) {
    if (!missing(f.number)) continue;
    f.detections.clear();
    f.embeddings.resize(0, 0);
  }
  return out;
}

// What the gap run must report at each present frame: the padded run's reports there plus the
// Deleted ones of the padded frames the gap run does not have, in ascending id.
template <class StepFn>
std::vector<std::vector<TrackReport>> expectedWithGaps(const std::vector<Frame>& all, StepFn step) {
  std::vector<std::vector<TrackReport>> out;
  std::vector<TrackReport> gap_deleted;
  for (const Frame& f : padded(all)) {
    const std::vector<TrackReport> reports = step(f);
    if (missing(f.number)) {
      for (const TrackReport& r : reports) {
        EXPECT_EQ(r.state == TrackState::Deleted || r.detection_index < 0, true);
        if (r.state == TrackState::Deleted) gap_deleted.push_back(r);
      }
      continue;
    }
    std::vector<TrackReport> merged = reports;
    merged.insert(merged.end(), gap_deleted.begin(), gap_deleted.end());
    std::stable_sort(merged.begin(), merged.end(), [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
    out.push_back(merged);
    gap_deleted.clear();
  }
  return out;
}

std::vector<int> allIndices(const Frame& f) {
  std::vector<int> v(f.detections.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

const ClassGroup kEveryClass{"all", {0, 1, 2, 3}};

TEST(FrameGap, ClassSolverGivesThePaddedSequencesTracks) {
  const auto frames = scene(5).detections.frames;
  for (bool reupdate : {false, true}) {
    SCOPED_TRACE(reupdate ? "reupdate_after_misses" : "plain");
    ClassSolver reference(kEveryClass, gapConfig(reupdate));
    const auto want = expectedWithGaps(frames, [&](const Frame& f) { return reference.step(f, allIndices(f)); });
    ClassSolver solver(kEveryClass, gapConfig(reupdate));
    const auto gapped = withGaps(frames);
    ASSERT_EQ(gapped.size(), want.size());
    std::int64_t previous = -1;
    bool ended_every_track = false;
    for (std::size_t i = 0; i < gapped.size(); ++i) {
      const std::size_t tracks_before = solver.trackCount();
      expectSameReports(solver.step(gapped[i], allIndices(gapped[i])), want[i], "frame " + std::to_string(gapped[i].number));
      ASSERT_FALSE(::testing::Test::HasFailure());
      const std::int64_t gap = gapped[i].number - previous - 1;
      EXPECT_LE(solver.gapFrames(), std::min<std::int64_t>(gap, kOutPatience));
      if (gap > kOutPatience && tracks_before > 0) {
        // Every track entering the gap ended in it: this frame's reports are Deleted ones and births.
        for (const TrackReport& r : solver.reports()) EXPECT_TRUE(r.state == TrackState::Deleted || r.age == 0);
        ended_every_track = true;
      }
      previous = gapped[i].number;
    }
    EXPECT_TRUE(ended_every_track);
  }
}

TEST(FrameGap, TrackerGivesThePaddedSequencesTracksForAnyThreadCount) {
  const auto frames = scene(9).detections.frames;
  Tracker reference(gapConfig(false));
  const auto want = expectedWithGaps(frames, [&](const Frame& f) { return reference.step(f).tracks; });
  const auto gapped = withGaps(frames);
  for (int threads : {1, 2, 8}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    TrackerConfig c = gapConfig(false);
    c.threads = threads;
    c.parallel_min_pairs = 0;
    Tracker tracker(c);
    for (std::size_t i = 0; i < gapped.size(); ++i) {
      expectSameReports(tracker.step(gapped[i]).tracks, want[i], "frame " + std::to_string(gapped[i].number));
      ASSERT_FALSE(::testing::Test::HasFailure());
    }
  }
}

// Five cars, confirmed; then nothing until `next`.
std::vector<TrackReport> stepAcross(ClassSolver& solver, std::int64_t first, std::int64_t next) {
  Frame f;
  for (int car = 0; car < 5; ++car) f.detections.push_back({0, 0.9f, Box::fromXywh(100.0 * car, 100, 60, 40)});
  for (std::int64_t k = 0; k < 4; ++k) {
    f.number = first + k;
    solver.step(f, allIndices(f));
  }
  EXPECT_EQ(solver.trackCount(), 5u);
  Frame later;
  later.number = next;
  later.detections = {{0, 0.9f, Box::fromXywh(700, 300, 60, 40)}};
  return solver.step(later, allIndices(later));
}

TEST(FrameGap, AGapLongerThanOutPatienceEndsEveryTrackInBoundedSteps) {
  const ClassGroup cars{"Car", {0}};
  for (const auto& [first, next] : {std::pair<std::int64_t, std::int64_t>{0, 4 + kOutPatience + 1},
                                    {0, 1'000'000'000'000'000},
                                    {-5, std::numeric_limits<std::int64_t>::max()}}) {
    SCOPED_TRACE("frames " + std::to_string(first) + ".. then " + std::to_string(next));
    ClassSolver solver(cars, gapConfig(false));
    const auto reports = stepAcross(solver, first, next);
    EXPECT_EQ(solver.gapFrames(), kOutPatience) << "each step costs a miss: out_patience of them end everything";
    ASSERT_EQ(reports.size(), 6u);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(reports[i].id, i + 1);
      EXPECT_EQ(reports[i].state, TrackState::Deleted);
      EXPECT_EQ(reports[i].misses, static_cast<std::uint32_t>(kOutPatience));
    }
    EXPECT_EQ(reports[5].id, 6u);  // the new car
    EXPECT_EQ(reports[5].age, 0u);
    EXPECT_EQ(solver.trackCount(), 1u);
  }
}

TEST(FrameGap, AShortGapIsMissesOnTheSameTracks) {
  ClassSolver solver(ClassGroup{"Car", {0}}, gapConfig(false));
  const auto reports = stepAcross(solver, 0, 3 + 3);  // frames 4 and 5 missing
  EXPECT_EQ(solver.gapFrames(), 2);
  ASSERT_EQ(reports.size(), 6u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(reports[i].state, TrackState::Effective);
    EXPECT_EQ(reports[i].misses, 3u);  // two in the gap, one in frame 6
    EXPECT_EQ(reports[i].age, 6u);
  }
}

TEST(FrameGap, AFrameNumberThatDoesNotIncreaseIsTheNextFrame) {
  const auto frames = scene(4).detections.frames;
  ClassSolver consecutive(kEveryClass, gapConfig(false)), repeated(kEveryClass, gapConfig(false));
  for (std::size_t i = 0; i < 60; ++i) {
    Frame f = frames[i];
    const auto want = consecutive.step(f, allIndices(f));
    f.number = i < 20 ? static_cast<std::int64_t>(i) : 40 - static_cast<std::int64_t>(i);  // 19, then 20 .. -19
    expectSameReports(repeated.step(f, allIndices(f)), want, "frame " + std::to_string(i));
    EXPECT_EQ(repeated.gapFrames(), 0);
  }
}

}  // namespace
}  // namespace cort
