#include "cort/app/reported_track_count.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/tracker.hpp"

namespace {

using cort::OutputParams;
using cort::app::ReportedTrackCount;
using cort::TrackReport;
using cort::TrackState;

TrackReport report(std::uint64_t id, TrackState state, std::uint32_t misses = 0) {
  TrackReport r;
  r.id = id;
  r.state = state;
  r.misses = misses;
  return r;
}

TEST(ReportedTrackCount, CountsEachReportedIdOnceAndForgetsDeletedOnes) {
  ReportedTrackCount c;
  const OutputParams out;  // effective and matched only
  c.add({report(1, TrackState::Tentative)}, out);
  EXPECT_EQ(c.count(), 0u);  // tentative: not reported by default
  c.add({report(1, TrackState::Effective), report(2, TrackState::Tentative)}, out);
  c.add({report(1, TrackState::Effective), report(2, TrackState::Effective)}, out);
  EXPECT_EQ(c.count(), 2u);
  EXPECT_EQ(c.live(), 2u);
  c.add({report(1, TrackState::Effective, 1), report(2, TrackState::Deleted)}, out);  // 1 dead-reckons
  EXPECT_EQ(c.count(), 2u);
  EXPECT_EQ(c.live(), 1u);
  c.add({report(1, TrackState::Deleted)}, out);
  EXPECT_EQ(c.count(), 2u);
  EXPECT_EQ(c.live(), 0u);
}

TEST(ReportedTrackCount, FollowsTheOutputSection) {
  OutputParams out;
  out.tentative = true;
  ReportedTrackCount c;
  c.add({report(7, TrackState::Tentative)}, out);
  c.add({report(7, TrackState::Deleted)}, out);
  EXPECT_EQ(c.count(), 1u);
}

TEST(ReportedTrackCount, MemoryFollowsLiveTracksNotHistory) {
  // A long synthetic run: thousands of identities come and go, yet the set holds only the
  // tracks alive at once, and the count matches the distinct reported ids.
  cort::synth::SceneSpec spec;
  spec.frames = 4000;
  spec.objects_per_class = {4, 3, 2};
  spec.embedding_dim = 0;
  cort::TrackerConfig config;
  config.classes = {"Car", "Pedestrian", "Cyclist"};
  const cort::synth::Scene scene = cort::synth::generateScene(spec, cort::ClassNames(config.classes));
  cort::Tracker tracker(config);
  ReportedTrackCount c;
  std::vector<char> seen;
  std::uint64_t distinct = 0;
  std::size_t max_live = 0;
  for (const cort::Frame& frame : scene.detections.frames) {
    const cort::FrameResult& r = tracker.step(frame);
    c.add(r.tracks, config.output);
    for (const TrackReport& t : r.tracks) {
      if (!cort::isReported(t, config.output)) continue;
      if (seen.size() <= t.id) seen.resize(t.id + 1, 0);
      if (!seen[t.id]) {
        seen[t.id] = 1;
        ++distinct;
      }
    }
    max_live = std::max(max_live, c.live());
  }
  EXPECT_EQ(c.count(), distinct);
  EXPECT_GT(distinct, 50u);
  EXPECT_LT(max_live, 40u);  // about the 9 objects on screen plus a few false positives
}

}  // namespace
