// Runs in cort-tracker: a stream whose frame number goes back (its publisher restarted), or that
// sends an end_of_stream DetectionFrame, ends its run. The tracker then publishes one TrackFrame
// with end_of_stream true (the run, the last tracked frame, the stamp of the message that ended
// it) listing every live track as Deleted and unreported, forgets the stream, and tracks what
// follows as run 1 with a fresh Tracker: it equals a fresh local cort::Tracker on that part.
// With a remote solver the solver starts the new run afresh too. Streams that come and go, more
// than an endpoint holds at once, are all tracked.
//
// DDS domains 192, 193, 194, 198.

#include <signal.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/dds/convert.hpp"
#include "cort/tracker/tracker.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/tracker_session.hpp"

namespace {

using namespace std::chrono_literals;
using cort::testing::TrackerSession;

struct Part {
  std::vector<cort::msg::DetectionFrame> detections;
  std::vector<cort::msg::EmbeddingFrame> embeddings;
};

// Frames 0..n-1 of a scene on stream cam0, stamped 1 ms apart from `first_stamp`.
Part partOf(const cort::synth::Scene& scene, std::int64_t first_stamp) {
  Part p;
  for (std::size_t k = 0; k < scene.detections.frames.size(); ++k) {
    cort::Frame f = scene.detections.frames[k];
    f.number = static_cast<std::int64_t>(k);
    p.detections.push_back(cort::dds::toDetectionsMessage(
        f, {"cam0", first_stamp + static_cast<std::int64_t>(k) * 1000000, 1242, 375}));
    p.embeddings.push_back(cort::dds::toEmbeddingsMessage(f, "cam0", "synthetic"));
  }
  return p;
}

// Publishes a part, embeddings first (as cort-replay does), paced a little.
void publish(TrackerSession& session, const Part& part, bool embeddings) {
  for (std::size_t k = 0; k < part.detections.size(); ++k) {
    if (embeddings) {
      EXPECT_TRUE(session.publish(part.embeddings[k]));
    }
    EXPECT_TRUE(session.publish(part.detections[k]));
    std::this_thread::sleep_for(1ms);  // pacing a camera's frames, not ordering anything
  }
}

cort::msg::DetectionFrame endOfStream(std::int64_t stamp) {
  cort::msg::DetectionFrame end;
  end.stream("cam0");
  end.stamp_ns(stamp);
  end.end_of_stream(true);
  return end;
}

// `got` (a run's TrackFrames) equals a fresh local Tracker on `part` (IoU-only where the service
// was, or everywhere without embeddings).
void expectFreshRun(const Part& part, const std::vector<cort::msg::TrackFrame>& got, std::uint32_t run,
                    bool embeddings) {
  cort::Tracker tracker(cort::testing::syntheticTrackerConfig().tracker);
  ASSERT_EQ(got.size(), part.detections.size()) << "run " << run;
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(got[k].run(), run);
    ASSERT_EQ(got[k].frame(), part.detections[k].frame());
    ASSERT_FALSE(got[k].end_of_stream());
    const bool joined = embeddings && !got[k].iou_only();
    const cort::Frame f = cort::dds::toFrame(part.detections[k], joined ? &part.embeddings[k] : nullptr);
    cort::testing::expectSameTracks(tracker.step(f), got[k]);
    if (::testing::Test::HasFailure()) return;
  }
}

// The run's end: one TrackFrame listing every track alive after `last` as Deleted, unreported.
void expectRunEnd(const cort::msg::TrackFrame& end, const cort::msg::TrackFrame& last, std::uint32_t run,
                  std::int64_t stamp) {
  EXPECT_TRUE(end.end_of_stream());
  EXPECT_EQ(end.stream(), "cam0");
  EXPECT_EQ(end.run(), run);
  EXPECT_EQ(end.frame(), last.frame());
  EXPECT_EQ(end.stamp_ns(), stamp);
  std::vector<std::uint64_t> live, ended;
  for (const auto& t : last.tracks())
    if (t.state() != cort::msg::TrackState::TRACK_DELETED) live.push_back(t.id());
  ASSERT_FALSE(live.empty()) << "nothing alive to end: the test shows nothing";
  for (const auto& t : end.tracks()) {
    ended.push_back(t.id());
    EXPECT_EQ(t.state(), cort::msg::TrackState::TRACK_DELETED) << "track " << t.id();
    EXPECT_FALSE(t.reported()) << "track " << t.id();
  }
  EXPECT_EQ(ended, live);
}

std::vector<cort::msg::TrackFrame> slice(const std::vector<cort::msg::TrackFrame>& v, std::size_t from, std::size_t n) {
  return {v.begin() + static_cast<std::ptrdiff_t>(from), v.begin() + static_cast<std::ptrdiff_t>(from + n)};
}

TEST(TrackerRuns, AFrameNumberGoingBackStartsAFreshRun) {
  const Part a = partOf(cort::testing::syntheticScene(60, 51), 1000000000);
  const Part b = partOf(cort::testing::syntheticScene(50, 52), 2000000000);
  TrackerSession session("stream-runs-restart", 192, {"-c", "synthetic", "--embeddings", "--join-wait-ms", "2000"}, true);
  ASSERT_TRUE(session.ready()) << session.log();
  publish(session, a, true);
  publish(session, b, true);  // frame 0 again: the publisher restarted
  ASSERT_EQ(session.finish(), 0) << session.log();
  const auto& got = session.received();
  ASSERT_EQ(got.size(), a.detections.size() + 1 + b.detections.size()) << session.log();
  expectFreshRun(a, slice(got, 0, a.detections.size()), 0, true);
  expectRunEnd(got[a.detections.size()], got[a.detections.size() - 1], 0, b.detections[0].stamp_ns());
  expectFreshRun(b, slice(got, a.detections.size() + 1, b.detections.size()), 1, true);
  const auto& stats = session.stats();
  EXPECT_EQ(stats.value("runs_ended_restart", 0), 1) << session.log();
  EXPECT_EQ(stats.value("runs_ended_end_of_stream", -1), 0);
  EXPECT_EQ(stats.value("runs", 0), 2);
  EXPECT_EQ(stats.value("streams", 0), 1);
  EXPECT_EQ(stats.value("frames", 0), static_cast<int>(a.detections.size() + b.detections.size()));
}

// An explicit end: the frame still waiting for its embeddings (the join wait is a minute) is
// tracked at once, IoU-only, before the end; frames after the end are run 1.
TEST(TrackerRuns, AnEndOfStreamEndsTheRunAndTracksWhatWaits) {
  Part a = partOf(cort::testing::syntheticScene(40, 53), 1000000000);
  const Part b = partOf(cort::testing::syntheticScene(30, 54), 3000000000);
  TrackerSession session("stream-runs-end", 193, {"-c", "synthetic", "--embeddings", "--join-wait-ms", "60000"}, true);
  ASSERT_TRUE(session.ready()) << session.log();
  const cort::msg::EmbeddingFrame never_sent = a.embeddings.back();
  a.embeddings.pop_back();
  for (std::size_t k = 0; k < a.detections.size(); ++k) {
    if (k < a.embeddings.size()) {
      EXPECT_TRUE(session.publish(a.embeddings[k]));
    }
    EXPECT_TRUE(session.publish(a.detections[k]));
  }
  constexpr std::int64_t kEndStamp = 2500000000;
  EXPECT_TRUE(session.publish(endOfStream(kEndStamp)));
  // The next run once the tracker ended this one: embeddings carry no run, and a new run's
  // first ones taken before the end would count as this run's, late (services/README.md).
  ASSERT_TRUE(session.waitForTracks(a.detections.size() + 1, 30s)) << session.log();
  publish(session, b, true);
  ASSERT_EQ(session.finish(), 0) << session.log();
  const auto& got = session.received();
  ASSERT_EQ(got.size(), a.detections.size() + 1 + b.detections.size()) << session.log();
  EXPECT_TRUE(got[a.detections.size() - 1].iou_only()) << "its embeddings never came";
  a.embeddings.push_back(never_sent);  // not used: the frame was tracked IoU-only
  expectFreshRun(a, slice(got, 0, a.detections.size()), 0, true);
  expectRunEnd(got[a.detections.size()], got[a.detections.size() - 1], 0, kEndStamp);
  expectFreshRun(b, slice(got, a.detections.size() + 1, b.detections.size()), 1, true);
  const auto& stats = session.stats();
  EXPECT_EQ(stats.value("runs_ended_end_of_stream", 0), 1) << session.log();
  EXPECT_EQ(stats.value("runs_ended_restart", -1), 0);
  EXPECT_EQ(stats.value("iou_only_run_end", 0), 1);
  EXPECT_EQ(stats.value("iou_only_late", -1), 0);
  EXPECT_EQ(stats.value("runs", 0), 2);
}

// A remote Car solver: told of the end (GroupFrame.end_of_stream), it drops the stream's solver,
// and the new run's Car tracks are a fresh solver's. Had it gone on with the old tracks, run 1
// would not equal a fresh local Tracker.
TEST(TrackerRuns, ARemoteSolverStartsTheNewRunAfresh) {
  constexpr int kDomain = 194;
  const cort::testing::ShmCleanup cleanup(kDomain);
  const Part a = partOf(cort::testing::syntheticScene(60, 55), 1000000000);
  const Part b = partOf(cort::testing::syntheticScene(50, 56), 2000000000);
  const auto dir = cort::testing::scratchDir("stream-runs-remote-solver");
  cort::testing::ChildProcess car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic --domain " +
                                      std::to_string(kDomain) + " --stats " + (dir / "car.json").string(),
                                  dir / "car.log");
  TrackerSession session("stream-runs-remote", kDomain,
                         {"-c", "synthetic", "--remote-groups", "Car", "--wait-solvers", "30", "--solver-timeout-ms",
                          "5000"},
                         false);
  ASSERT_TRUE(session.ready()) << session.log();
  publish(session, a, false);
  publish(session, b, false);
  ASSERT_EQ(session.finish(), 0) << session.log();
  const auto& got = session.received();
  ASSERT_EQ(got.size(), a.detections.size() + 1 + b.detections.size()) << session.log();
  expectFreshRun(a, slice(got, 0, a.detections.size()), 0, false);
  expectRunEnd(got[a.detections.size()], got[a.detections.size() - 1], 0, b.detections[0].stamp_ns());
  expectFreshRun(b, slice(got, a.detections.size() + 1, b.detections.size()), 1, false);
  EXPECT_EQ(session.stats().value("failovers", -1), 0) << session.log();
  EXPECT_GT(session.stats().value("remote_frames", 0), 0) << session.log();
  car.signal(SIGINT);
  ASSERT_EQ(car.wait(10s), 0) << car.log();
  const auto solver = cort::testing::readStats(dir / "car.json");
  // The restart's end, and the one the tracker sends at exit (which SIGINT may overtake).
  EXPECT_GE(cort::testing::count(solver, "runs_ended"), 1u) << car.log();
  EXPECT_LE(cort::testing::count(solver, "runs_ended"), 2u) << car.log();
  EXPECT_EQ(cort::testing::count(solver, "runs_replaced"), 0u) << "every run change came with its end";
}

// Streams come and go: more of them over the tracker's life than its DDS endpoints hold at once
// (--max-streams 16: 16 instances on this test's writer, 32 on the tracker's), one after another
// at a camera's pace (100 Hz). Each ends with
// end_of_stream, and every one is tracked and ended: the tracker unregisters an ended stream's
// instance on cort/tracks once its samples are acknowledged (dds::Writer), and so does this
// publisher on cort/detections.
TEST(TrackerRuns, ManyStreamsComeAndGo) {
  constexpr int kStreams = 80;
  constexpr int kFrames = 5;
  const auto scene = cort::testing::syntheticScene(kFrames, 57);
  TrackerSession session("stream-runs-churn", 198, {"-c", "synthetic", "--max-streams", "16"}, false, 16);
  ASSERT_TRUE(session.ready()) << session.log();
  auto next = std::chrono::steady_clock::now();
  for (int s = 0; s < kStreams; ++s) {
    const std::string name = "cam" + std::to_string(s);
    for (int k = 0; k < kFrames; ++k) {
      std::this_thread::sleep_until(next);  // the camera's pace, not ordering anything
      next += 10ms;
      cort::Frame f = scene.detections.frames[static_cast<std::size_t>(k)];
      f.number = k;
      ASSERT_TRUE(session.publish(cort::dds::toDetectionsMessage(f, {name, 1, 1242, 375}))) << "stream " << s;
    }
    cort::msg::DetectionFrame end = endOfStream(2);
    end.stream(name);
    ASSERT_TRUE(session.endStream(end)) << "stream " << s;
    ASSERT_TRUE(session.waitForTracks(static_cast<std::size_t>((s + 1) * (kFrames + 1)), 30s))
        << "stream " << s << "\n" << session.log();
  }
  ASSERT_EQ(session.finish(), 0) << session.log();
  EXPECT_EQ(session.received().size(), static_cast<std::size_t>(kStreams * (kFrames + 1)));
  EXPECT_EQ(session.stats().value("runs_ended_end_of_stream", 0), kStreams) << session.log();
  EXPECT_EQ(session.stats().value("streams", 0), kStreams);
  EXPECT_EQ(session.stats().value("publish_failures", -1), 0);
}

}  // namespace
