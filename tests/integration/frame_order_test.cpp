// Frame order per stream in cort-tracker (services/README.md, "Frame order"): a frame number
// that comes again is dropped and counted, and the stream goes on unchanged; a frame number far
// ahead (more than --max-frame-gap) and one going back each end the run (counted) and the frames
// after start a fresh one, with stage 2 on from its first frame. Each run equals a fresh local
// cort::Tracker (what cort-track computes) on its frames, embeddings joined.
//
// DDS domain 219.

#include <cstdint>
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

// One frame as published: its detections and embeddings (numbered as published).
struct Published {
  cort::msg::DetectionFrame detections;
  cort::msg::EmbeddingFrame embeddings;
};

Published publishedAs(cort::Frame f, std::int64_t number, const std::string& stream) {
  f.number = number;
  return {cort::dds::toDetectionsMessage(f, {stream, 1000000 + number, 1242, 375}),
          cort::dds::toEmbeddingsMessage(f, stream, "synthetic")};
}

void publish(TrackerSession& session, const Published& p) {
  EXPECT_TRUE(session.publish(p.embeddings));  // first, as cort-replay does
  EXPECT_TRUE(session.publish(p.detections));
  std::this_thread::sleep_for(1ms);  // a camera's pace, not ordering anything
}

cort::msg::DetectionFrame endOf(const std::string& stream) {
  cort::msg::DetectionFrame end;
  end.stream(stream);
  end.stamp_ns(5000000);
  end.end_of_stream(true);
  return end;
}

// The runs of `stream` among `got`: each run's TrackFrames, its end (end_of_stream) last.
std::vector<std::vector<cort::msg::TrackFrame>> runsOf(const std::vector<cort::msg::TrackFrame>& got,
                                                       const std::string& stream) {
  std::vector<std::vector<cort::msg::TrackFrame>> runs;
  for (const auto& f : got) {
    if (f.stream() != stream) continue;
    if (runs.empty() || runs.back().back().end_of_stream()) runs.emplace_back();
    runs.back().push_back(f);
  }
  return runs;
}

// `run` (its end last) equals a fresh local Tracker on `frames`, every frame joined with its
// embeddings (stage 2 on).
void expectFreshRun(const std::vector<Published>& frames, const std::vector<cort::msg::TrackFrame>& run,
                    std::uint32_t number) {
  ASSERT_EQ(run.size(), frames.size() + 1) << "run " << number;
  cort::Tracker tracker(cort::testing::syntheticTrackerConfig().tracker);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    SCOPED_TRACE("run " + std::to_string(number) + " frame " + std::to_string(frames[k].detections.frame()));
    ASSERT_EQ(run[k].run(), number);
    ASSERT_EQ(run[k].frame(), frames[k].detections.frame());
    EXPECT_FALSE(run[k].iou_only()) << "stage 2 was off";
    cort::testing::expectSameTracks(tracker.step(cort::dds::toFrame(frames[k].detections, &frames[k].embeddings)),
                                    run[k]);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_TRUE(run.back().end_of_stream());
  EXPECT_EQ(run.back().run(), number);
}

TEST(FrameOrder, DuplicatesAreDroppedJumpsAndStepsBackEndTheRun) {
  const auto scene = cort::testing::syntheticScene(60, 91).detections.frames;
  TrackerSession session("frame-order", 219,
                         {"-c", "synthetic", "--embeddings", "--join-wait-ms", "5000", "--max-frame-gap", "100"}, true);
  ASSERT_TRUE(session.ready()) << session.log();
  constexpr std::int64_t kInjected = 1000000000000;  // far beyond any gap

  // cam0: 0..40 with frame 20 sent twice, an injected frame kInjected, then 41..59.
  std::vector<Published> cam0_run0, cam0_run1, cam0_run2;
  for (int k = 0; k <= 40; ++k) {
    cam0_run0.push_back(publishedAs(scene[static_cast<std::size_t>(k)], k, "cam0"));
    publish(session, cam0_run0.back());
    if (k == 20) publish(session, cam0_run0.back());  // the duplicate: dropped
  }
  cam0_run1.push_back(publishedAs(scene[40], kInjected, "cam0"));
  publish(session, cam0_run1.back());
  for (int k = 41; k < 60; ++k) {
    cam0_run2.push_back(publishedAs(scene[static_cast<std::size_t>(k)], k, "cam0"));
    publish(session, cam0_run2.back());
  }
  ASSERT_TRUE(session.endStream(endOf("cam0")));

  // cam1: 0..30, 32, then 31 (it went back: a restart), 33..40.
  std::vector<Published> cam1_run0, cam1_run1;
  for (int k = 0; k <= 30; ++k) cam1_run0.push_back(publishedAs(scene[static_cast<std::size_t>(k)], k, "cam1"));
  cam1_run0.push_back(publishedAs(scene[32], 32, "cam1"));
  cam1_run1.push_back(publishedAs(scene[31], 31, "cam1"));
  for (int k = 33; k <= 40; ++k) cam1_run1.push_back(publishedAs(scene[static_cast<std::size_t>(k)], k, "cam1"));
  for (const auto& p : cam1_run0) publish(session, p);
  for (const auto& p : cam1_run1) publish(session, p);
  ASSERT_TRUE(session.endStream(endOf("cam1")));
  ASSERT_EQ(session.finish(), 0) << session.log();

  const auto cam0 = runsOf(session.received(), "cam0");
  ASSERT_EQ(cam0.size(), 3u) << session.log();
  expectFreshRun(cam0_run0, cam0[0], 0);
  expectFreshRun(cam0_run1, cam0[1], 1);
  expectFreshRun(cam0_run2, cam0[2], 2);
  const auto cam1 = runsOf(session.received(), "cam1");
  ASSERT_EQ(cam1.size(), 2u) << session.log();
  expectFreshRun(cam1_run0, cam1[0], 0);
  expectFreshRun(cam1_run1, cam1[1], 1);

  const auto& stats = session.stats();
  EXPECT_EQ(stats.value("duplicate_frames", 0), 1) << session.log();
  EXPECT_EQ(stats.value("frame_jumps", 0), 1);
  EXPECT_EQ(stats.value("runs_ended_jump", 0), 1);
  EXPECT_EQ(stats.value("runs_ended_restart", 0), 2);  // cam0 after the injected frame, cam1 at 31
  EXPECT_EQ(stats.value("runs_ended_end_of_stream", 0), 2);
  EXPECT_EQ(stats.value("runs", 0), 5);
  EXPECT_EQ(stats.value("iou_only_late", -1), 0);
  EXPECT_NE(session.log().find("cort/detections stream 'cam0' frame 20: the run's last frame number again, dropped"),
            std::string::npos)
      << session.log();
  EXPECT_NE(session.log().find("cort/detections stream 'cam0' frame 1000000000000: 4294967296 or more frames after frame 40, "
                               "more than --max-frame-gap 100"),
            std::string::npos)
      << session.log();
}

}  // namespace
