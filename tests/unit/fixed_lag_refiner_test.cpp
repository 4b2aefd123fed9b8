// FixedLagRefiner on a real tracker's output (a synthetic scene with misses and clutter): with a
// lag of 0 the rows are the online ones (isReported), with a lag of at least what the offline
// refinement holds they are the offline ones (OfflineTrackBuffer over the whole run), frame by
// frame; at any lag each frame comes out exactly once, in order, `lag` frames after it went in,
// ids ascending.

#include "cort/offline/fixed_lag_refiner.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/tracker.hpp"
#include "unit/track_report_checks.hpp"

namespace cort {
namespace {

using testing::expectSameReports;
using Rows = std::vector<OfflineTrackBuffer::FrameRows>;

const std::vector<std::string> kClasses = {"Car", "Pedestrian"};

std::vector<FrameResult> trackedScene() {
  synth::SceneSpec spec;
  spec.objects_per_class = {6, 4};
  spec.frames = 300;
  spec.miss_rate = 0.15;          // gaps to interpolate, tracks confirmed late
  spec.false_positive_rate = 1.0;  // clutter: short tracks to drop
  spec.embedding_dim = 0;
  spec.seed = 5;
  const auto scene = synth::generateScene(spec, ClassNames(kClasses));
  TrackerConfig c;
  c.classes = kClasses;
  c.lifecycle = {/*in_patience=*/2, /*out_patience=*/6};
  Tracker tracker(c);
  std::vector<FrameResult> out;
  for (const Frame& f : scene.detections.frames) out.push_back(tracker.step(f));
  return out;
}

const OfflineParams kOffline{/*backfill_tentative=*/true, /*max_interpolation_gap=*/5, /*min_track_hits=*/6};

Rows offline(const std::vector<FrameResult>& frames, std::size_t* held) {
  OfflineTrackBuffer buffer(kOffline, OutputParams{});
  Rows out;
  for (const FrameResult& f : frames) {
    buffer.add(f);
    for (auto& r : buffer.take()) out.push_back(std::move(r));
  }
  for (auto& r : buffer.finish()) out.push_back(std::move(r));
  *held = buffer.maxHeldFrames();
  return out;
}

// Every frame through a refiner of `lag`, checking when each comes out.
Rows lagged(const std::vector<FrameResult>& frames, std::size_t lag) {
  FixedLagRefiner refiner(kOffline, OutputParams{}, lag);
  Rows out;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    Rows now = refiner.add(frames[k]);
    EXPECT_EQ(now.size(), k >= lag ? 1u : 0u) << "add " << k;
    if (!now.empty()) {
      EXPECT_EQ(now.front().first, frames[k - lag].frame) << "add " << k << ": frame k - lag comes out";
    }
    for (auto& r : now) out.push_back(std::move(r));
  }
  Rows rest = refiner.finish();
  EXPECT_EQ(rest.size(), std::min(lag, frames.size()));
  for (auto& r : rest) out.push_back(std::move(r));
  return out;
}

void expectSameRows(const Rows& got, const Rows& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].first, want[i].first) << what;
    expectSameReports(got[i].second, want[i].second, what + ", frame " + std::to_string(got[i].first));
  }
}

TEST(FixedLagRefiner, ALagOfZeroGivesTheOnlineRows) {
  const auto frames = trackedScene();
  Rows online;
  for (const FrameResult& f : frames) {
    std::vector<TrackReport> rows;
    for (const TrackReport& r : f.tracks)
      if (isReported(r, OutputParams{})) rows.push_back(r);
    online.emplace_back(f.frame, rows);
  }
  expectSameRows(lagged(frames, 0), online, "lag 0");
}

TEST(FixedLagRefiner, ALagAsLongAsTheRefinementHoldsGivesTheOfflineRows) {
  const auto frames = trackedScene();
  std::size_t held = 0;
  const Rows whole = offline(frames, &held);
  ASSERT_GT(held, 8u) << "the scene must make the refinement hold frames";
  expectSameRows(lagged(frames, held), whole, "lag " + std::to_string(held));
  expectSameRows(lagged(frames, frames.size() + 10), whole, "a lag longer than the run");
  // Shorter lags differ somewhere (the test would not see a refiner that ignored its lag).
  const Rows short_lag = lagged(frames, 2);
  ASSERT_EQ(short_lag.size(), whole.size());
  bool differs = false;
  for (std::size_t i = 0; i < whole.size() && !differs; ++i) differs = short_lag[i].second.size() != whole[i].second.size();
  EXPECT_TRUE(differs) << "a lag of 2 should not already give the offline rows on this scene";
}

TEST(FixedLagRefiner, EveryLagGivesEachFrameOnceWithAscendingIds) {
  const auto frames = trackedScene();
  for (std::size_t lag : {1, 3, 7, 20}) {
    const Rows out = lagged(frames, lag);
    ASSERT_EQ(out.size(), frames.size()) << "lag " << lag;
    for (std::size_t i = 0; i < out.size(); ++i) {
      EXPECT_EQ(out[i].first, frames[i].frame) << "lag " << lag;
      for (std::size_t k = 1; k < out[i].second.size(); ++k) ASSERT_LT(out[i].second[k - 1].id, out[i].second[k].id);
    }
  }
}

}  // namespace
}  // namespace cort
