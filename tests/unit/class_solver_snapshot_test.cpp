// ClassSolver::snapshot / restore: a solver restored from another's snapshot and stepped over the
// same frames reports exactly what the original reports, ids, boxes and counters bit for bit,
// whatever frame the snapshot was taken after (appearance histories, class votes, dead
// reckoning and re-updates included); an inconsistent snapshot is refused, naming the track and
// field, and changes nothing.

#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/tracker/class_solver.hpp"
#include "unit/track_report_checks.hpp"
#include "unit/voting_scene.hpp"

namespace cort {
namespace {

using testing::everyDetection;
using testing::expectSameReports;

const ClassGroup& kAll = testing::kVotingGroup;

TrackerConfig config(bool reupdate) {
  TrackerConfig c;
  c.classes = testing::kVotingClasses;
  c.lifecycle = {/*in_patience=*/1, /*out_patience=*/8};
  c.reupdate_after_misses = reupdate;
  c.output.dead_reckoned = true;
  c.stage2.history = 4;
  return c;
}

synth::Scene scene() { return testing::votingScene(120); }

void expectSameSnapshot(const GroupSnapshot& a, const GroupSnapshot& b) {
  EXPECT_EQ(a.next_local_id, b.next_local_id);
  EXPECT_EQ(a.stepped, b.stepped);
  EXPECT_EQ(a.last_frame, b.last_frame);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t k = 0; k < a.tracks.size(); ++k) {
    const TrackSnapshot &x = a.tracks[k], &y = b.tracks[k];
    const std::string where = "track " + std::to_string(k);
    EXPECT_EQ(x.local_id, y.local_id) << where;
    EXPECT_EQ(x.state, y.state) << where;
    EXPECT_EQ(x.covariance, y.covariance) << where;
    EXPECT_EQ(x.observed_state, y.observed_state) << where;
    EXPECT_EQ(x.observed_covariance, y.observed_covariance) << where;
    EXPECT_EQ(x.lifecycle, y.lifecycle) << where;
    EXPECT_EQ(x.in_counter, y.in_counter) << where;
    EXPECT_EQ(x.age, y.age) << where;
    EXPECT_EQ(x.hits, y.hits) << where;
    EXPECT_EQ(x.misses, y.misses) << where;
    EXPECT_EQ(x.votes, y.votes) << where;
    EXPECT_EQ(x.embedding_size, y.embedding_size) << where;
    EXPECT_EQ(x.embedding_next, y.embedding_next) << where;
    EXPECT_EQ(x.embeddings, y.embeddings) << where;
    EXPECT_EQ(x.last_detection, y.last_detection) << where;
    EXPECT_EQ(x.last_score, y.last_score) << where;
  }
}

TEST(ClassSolverSnapshot, ARestoredSolverGoesOnExactly) {
  const auto s = scene();
  const auto& frames = s.detections.frames;
  for (bool reupdate : {false, true}) {
    for (std::size_t after : {std::size_t{0}, std::size_t{17}, std::size_t{64}, frames.size() - 2}) {
      SCOPED_TRACE("reupdate " + std::to_string(reupdate) + ", snapshot after frame " + std::to_string(after));
      ClassSolver original(kAll, config(reupdate));
      ClassSolver restored(kAll, config(reupdate));
      std::size_t compared = 0, with_history = 0;
      for (std::size_t f = 0; f < frames.size(); ++f) {
        const auto& reports = original.step(frames[f], everyDetection(frames[f]));
        if (f == after) {
          const GroupSnapshot snap = original.snapshot();
          ASSERT_FALSE(snap.tracks.empty());
          for (const TrackSnapshot& t : snap.tracks) with_history += t.embedding_size > 0 ? 1 : 0;
          restored.restore(snap);
          EXPECT_EQ(restored.trackCount(), original.trackCount());
        }
        if (f <= after) continue;
        expectSameReports(reports, restored.step(frames[f], everyDetection(frames[f])), "frame " + std::to_string(f));
        ++compared;
      }
      EXPECT_EQ(compared, frames.size() - after - 1);
      expectSameSnapshot(original.snapshot(), restored.snapshot());  // the state nothing reports too
      EXPECT_GT(with_history, 0u) << "the snapshot must carry appearance histories";
    }
  }
}

TEST(ClassSolverSnapshot, ASnapshotOfARestoredSolverIsTheSame) {
  const auto s = scene();
  ClassSolver a(kAll, config(true));
  for (std::size_t f = 0; f < 40; ++f) a.step(s.detections.frames[f], everyDetection(s.detections.frames[f]));
  const GroupSnapshot first = a.snapshot();
  ClassSolver b(kAll, config(true));
  b.restore(first);
  expectSameSnapshot(first, b.snapshot());
}

TEST(ClassSolverSnapshot, AnInconsistentSnapshotIsRefusedNamingTheTrackAndChangesNothing) {
  const auto s = scene();
  ClassSolver a(kAll, config(false));
  for (std::size_t f = 0; f < 30; ++f) a.step(s.detections.frames[f], everyDetection(s.detections.frames[f]));
  const GroupSnapshot good = a.snapshot();
  ASSERT_GE(good.tracks.size(), 2u);
  const auto refused = [&](GroupSnapshot bad, const std::string& expected) {
    ClassSolver b(kAll, config(false));
    b.restore(good);
    try {
      b.restore(bad);
      ADD_FAILURE() << "accepted; expected: " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    EXPECT_EQ(b.trackCount(), good.tracks.size()) << "a refused snapshot changes nothing";
  };
  GroupSnapshot bad = good;
  std::swap(bad.tracks[0], bad.tracks[1]);
  refused(bad, "track 1 (id " + std::to_string(good.tracks[0].local_id) + "): local_id is not ascending");
  bad = good;
  bad.next_local_id = bad.tracks.back().local_id;
  refused(bad, "not below next_local_id");
  bad = good;
  bad.tracks[1].covariance[9] = std::numeric_limits<double>::quiet_NaN();
  refused(bad, "track 1 (id " + std::to_string(good.tracks[1].local_id) + "): a filter value is not finite");
  bad = good;
  bad.tracks[0].votes.pop_back();
  refused(bad, "3 votes for a group of 4 classes");
  bad = good;
  bad.tracks[0].embedding_size = bad.tracks[0].embedding_capacity + 1;
  refused(bad, "the embedding store is inconsistent");
  bad = good;
  bad.tracks[0].embeddings.push_back(1.0f);
  refused(bad, "the embedding store is inconsistent");
  bad = good;
  bad.tracks[0].lifecycle = TrackState::Deleted;
  refused(bad, "lifecycle is neither tentative nor effective");
}

}  // namespace
}  // namespace cort
