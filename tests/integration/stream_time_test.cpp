// Time in cort-tracker: a stream that gives its frame rate has its missing frames counted from
// the stamps, not from the frame numbers (a camera driver that numbers messages, not frames).
// The publisher here numbers its frames 0, 1, 2, ... without a gap, and stamps them 0.1 s apart
// except once, where 1.1 s pass:
//  - with frame_rate 10 that is 11 frames: the tracks equal a local cort::Tracker's on the same
//    frames numbered with a gap of 11, and the TrackFrames keep the publisher's numbers;
//  - without frame_rate the stamps are not looked at: the tracks equal a local run on the
//    consecutive numbers.
// The two local runs differ (the gap changes the tracks), so each comparison means something.
//
// DDS domains 190 and 191.

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/dds/convert.hpp"
#include "cort/tracker/tracker.hpp"
#include "integration/tracker_session.hpp"

namespace {

using cort::testing::TrackerSession;

constexpr int kFrames = 80;
constexpr int kGapAfter = 39;  // the 1.1 s pass between frames 39 and 40
constexpr std::int64_t kPeriodNs = 100000000;
constexpr std::int64_t kStart = 5000000000;

std::int64_t stampOf(int k) { return kStart + (k + (k > kGapAfter ? 10 : 0)) * kPeriodNs; }

std::vector<cort::msg::DetectionFrame> framesToPublish(const cort::synth::Scene& scene, float frame_rate) {
  std::vector<cort::msg::DetectionFrame> out;
  for (std::size_t k = 0; k < scene.detections.frames.size(); ++k) {
    cort::msg::DetectionFrame m =
        cort::dds::toDetectionsMessage(scene.detections.frames[k], {"cam0", stampOf(static_cast<int>(k)), 1242, 375});
    m.frame(static_cast<std::int64_t>(k));
    m.frame_rate(frame_rate);
    out.push_back(std::move(m));
  }
  return out;
}

// What a local Tracker gives for the scene's frames numbered k, or k + `gap` - 1 after the gap.
std::vector<cort::FrameResult> localRun(const cort::synth::Scene& scene, std::int64_t gap) {
  cort::Tracker tracker(cort::testing::syntheticTrackerConfig().tracker);
  std::vector<cort::FrameResult> out;
  for (std::size_t k = 0; k < scene.detections.frames.size(); ++k) {
    cort::Frame f = scene.detections.frames[k];
    f.embeddings.resize(0, 0);  // IoU-only, as the service without --embeddings
    f.number = static_cast<std::int64_t>(k) + (static_cast<int>(k) > kGapAfter ? gap - 1 : 0);
    out.push_back(tracker.step(f));
  }
  return out;
}

std::vector<cort::msg::TrackFrame> serviceRun(const std::string& name, int domain,
                                              const std::vector<cort::msg::DetectionFrame>& frames,
                                              nlohmann::json* stats, std::string* log) {
  TrackerSession session(name, domain, {"-c", "synthetic"}, false);
  EXPECT_TRUE(session.ready()) << session.log();
  for (const auto& m : frames) EXPECT_TRUE(session.publish(m));
  EXPECT_EQ(session.finish(), 0) << session.log();
  *stats = session.stats();
  *log = session.log();
  return session.received();
}

void expectEqual(const std::vector<cort::FrameResult>& local, const std::vector<cort::msg::TrackFrame>& got,
                 const std::string& log) {
  ASSERT_EQ(got.size(), local.size()) << log;
  for (std::size_t k = 0; k < local.size(); ++k) {
    ASSERT_EQ(got[k].frame(), static_cast<std::int64_t>(k)) << "the publisher's frame numbers";
    ASSERT_EQ(got[k].run(), 0u);
    ASSERT_FALSE(got[k].end_of_stream());
    cort::testing::expectSameTracks(local[k], got[k]);
    if (::testing::Test::HasFailure()) return;
  }
}

bool sameTracks(const cort::FrameResult& a, const cort::FrameResult& b) {
  if (a.tracks.size() != b.tracks.size()) return false;
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    const auto &x = a.tracks[i], &y = b.tracks[i];
    if (x.id != y.id || x.state != y.state || x.misses != y.misses || x.box.x1 != y.box.x1 || x.box.y1 != y.box.y1)
      return false;
  }
  return true;
}

TEST(StreamTime, AFrameRateCountsTheFramesBetweenStamps) {
  const auto scene = cort::testing::syntheticScene(kFrames, 41);
  const auto gapped = localRun(scene, 11);
  const auto consecutive = localRun(scene, 1);
  bool differ = false;
  for (std::size_t k = kGapAfter + 1; k < gapped.size(); ++k) differ = differ || !sameTracks(gapped[k], consecutive[k]);
  ASSERT_TRUE(differ) << "the scene does not tell a gap of 11 from consecutive frames";

  nlohmann::json stats;
  std::string log;
  const auto got = serviceRun("stream-time-rate", 190, framesToPublish(scene, 10.0f), &stats, &log);
  expectEqual(gapped, got, log);
  EXPECT_EQ(stats.value("frames", 0), kFrames) << log;
}

TEST(StreamTime, WithoutAFrameRateTheStampsAreIgnored) {
  const auto scene = cort::testing::syntheticScene(kFrames, 41);
  nlohmann::json stats;
  std::string log;
  const auto got = serviceRun("stream-time-no-rate", 191, framesToPublish(scene, 0.0f), &stats, &log);
  expectEqual(localRun(scene, 1), got, log);
  EXPECT_EQ(stats.value("frames", 0), kFrames) << log;
}

}  // namespace
