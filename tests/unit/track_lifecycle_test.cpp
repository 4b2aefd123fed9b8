#include "cort/track/track_lifecycle.hpp"

#include <gtest/gtest.h>

namespace cort {
namespace {

TEST(TrackLifecycle, ConfirmsAfterInPatienceConsecutiveMatches) {
  TrackLifecycle t({/*in_patience=*/2, /*out_patience=*/3});
  EXPECT_EQ(t.state(), TrackState::Tentative);
  EXPECT_EQ(t.hits(), 1u);
  t.beginFrame();
  t.onMatch();
  EXPECT_EQ(t.state(), TrackState::Tentative);
  t.beginFrame();
  t.onMatch();
  EXPECT_EQ(t.state(), TrackState::Effective);
  EXPECT_EQ(t.hits(), 3u);
  EXPECT_EQ(t.age(), 2u);
}

TEST(TrackLifecycle, AConfidentBirthIsEffectiveAtOnceADoubtfulOneWaitsInPatience) {
  const LifecycleParams params{/*in_patience=*/2, /*out_patience=*/3, /*confirm_score=*/0.95};
  EXPECT_EQ(TrackLifecycle(params, 0.95).state(), TrackState::Effective);  // at the threshold
  EXPECT_EQ(TrackLifecycle(params, 0.99).state(), TrackState::Effective);
  TrackLifecycle doubtful(params, 0.94);
  EXPECT_EQ(doubtful.state(), TrackState::Tentative);
  doubtful.beginFrame();
  doubtful.onMatch();
  doubtful.beginFrame();
  doubtful.onMatch();
  EXPECT_EQ(doubtful.state(), TrackState::Effective);
  // 0 is off: every birth waits, whatever its score.
  EXPECT_EQ(TrackLifecycle({2, 3, 0.0}, 1.0).state(), TrackState::Tentative);
  // A confident birth is an effective track like any other: out_patience misses delete it.
  TrackLifecycle confident(params, 0.99);
  for (int i = 0; i < 3; ++i) confident.onMiss();
  EXPECT_EQ(confident.state(), TrackState::Deleted);
}

TEST(TrackLifecycle, TentativeTrackThatMissesIsDeleted) {
  TrackLifecycle t({2, 30});
  t.beginFrame();
  t.onMatch();
  t.beginFrame();
  t.onMiss();
  EXPECT_EQ(t.state(), TrackState::Deleted);
}

TEST(TrackLifecycle, EffectiveTrackIsDeletedAtOutPatienceMisses) {
  TrackLifecycle t({0, 3});
  EXPECT_EQ(t.state(), TrackState::Effective);  // in_patience 0: confirmed at birth
  t.onMiss();
  t.onMiss();
  EXPECT_EQ(t.state(), TrackState::Effective);
  EXPECT_EQ(t.misses(), 2u);
  t.onMatch();  // a match resets the miss counter
  EXPECT_EQ(t.misses(), 0u);
  t.onMiss();
  t.onMiss();
  EXPECT_EQ(t.state(), TrackState::Effective);
  t.onMiss();
  EXPECT_EQ(t.state(), TrackState::Deleted);
  t.onMatch();  // nothing brings a deleted track back
  EXPECT_EQ(t.state(), TrackState::Deleted);
}

TEST(TrackLifecycle, OutPatienceOneDeletesOnFirstMiss) {
  TrackLifecycle t({0, 1});
  t.onMiss();
  EXPECT_TRUE(t.isDeleted());
}

}  // namespace
}  // namespace cort
