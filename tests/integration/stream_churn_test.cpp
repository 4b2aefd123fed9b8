// Stream churn (issue 9, case 4): 1,800 short-lived streams through one cort-tracker leave its
// threads where they were and its memory near where it was. Before one shared pool (issue 8)
// every stream's Tracker had a pool of its own: 1,800 streams took the tracker from 69 to 1,809
// threads. Half the streams end with end_of_stream; the other half just stop (their publisher
// unregisters them without a word) and expire after --stream-timeout 0.5. The tracker's threads
// and resident memory (/proc/PID/status) are read after a warm-up at the same concurrency and
// again once every stream has ended.
//
// DDS domain 218.

#include <sys/types.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/dds/convert.hpp"
#include "integration/tracker_session.hpp"

namespace {

using namespace std::chrono_literals;
using cort::testing::TrackerSession;

// A process's thread count and resident set (kB), from /proc/PID/status.
struct ProcessUse {
  long threads = 0, rss_kb = 0;
};
ProcessUse useOf(pid_t pid) {
  ProcessUse u;
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Threads:", 0) == 0) u.threads = std::stol(line.substr(8));
    if (line.rfind("VmRSS:", 0) == 0) u.rss_kb = std::stol(line.substr(6));
  }
  return u;
}

std::size_t ends(const std::vector<cort::msg::TrackFrame>& frames) {
  std::size_t n = 0;
  for (const auto& f : frames) n += f.end_of_stream();
  return n;
}

TEST(StreamChurn, ManyShortStreamsLeaveThreadsAndMemoryWhereTheyWere) {
  constexpr int kBatch = 50, kWarmBatches = 4, kChurnBatches = 36;  // 200 streams, then 1,800
  constexpr int kFrames = 3;
  // Resident memory may end this much above the warm-up's: what a per-stream leak of 2.3 KB over
  // 1,800 streams would exceed (issue 9 measured 36 KB per stream before streams expired).
  constexpr long kRssSlackKb = 4096;
  const auto scene = cort::testing::syntheticScene(kFrames, 71);
  TrackerSession session("stream-churn", 218, {"-c", "synthetic", "--stream-timeout", "0.5"}, false);
  ASSERT_TRUE(session.ready()) << session.log();
  std::size_t expected = 0;  // TrackFrames: each stream's frames and its end
  int next = 0;
  const auto batch = [&] {
    std::vector<cort::msg::DetectionFrame> keys;
    for (int k = 0; k < kFrames; ++k)
      for (int s = 0; s < kBatch; ++s) {
        cort::Frame f = scene.detections.frames[static_cast<std::size_t>(k)];
        f.number = k;
        auto m = cort::dds::toDetectionsMessage(f, {"churn" + std::to_string(next + s), 1, 1242, 375});
        ASSERT_TRUE(session.publish(m));
        if (k == 0) keys.push_back(std::move(m));
      }
    for (int s = 0; s < kBatch; s += 2) {  // every other stream says it ended
      cort::msg::DetectionFrame end;
      end.stream(keys[static_cast<std::size_t>(s)].stream());
      end.stamp_ns(2);
      end.end_of_stream(true);
      ASSERT_TRUE(session.publish(end));
    }
    // Every stream is over for its publisher, which unregisters it (so DDS frees the instance in
    // the tracker's reader): the silent ones are left to the tracker's expiry.
    for (const auto& key : keys) session.unregisterWhenAcknowledged(key);
    next += kBatch;
    expected += kBatch * (kFrames + 1);
  };
  for (int b = 0; b < kWarmBatches; ++b) {
    batch();
    ASSERT_TRUE(session.waitForTracks(expected, 60s)) << session.log();
  }
  const ProcessUse before = useOf(session.trackerPid());
  for (int b = 0; b < kChurnBatches; ++b) {
    batch();
    // Every frame of the batch back; the silent streams' ends follow within about a second.
    // Waiting here too keeps the streams held at once near those of the warm-up.
    ASSERT_TRUE(session.waitForTracks(expected - kBatch / 2, 60s)) << session.log();
    ASSERT_TRUE(session.waitForTracks(expected, 60s)) << session.log();
  }
  ASSERT_EQ(ends(session.received()), static_cast<std::size_t>(next));
  const ProcessUse after = useOf(session.trackerPid());
  std::printf("tracker: threads %ld -> %ld, VmRSS %ld -> %ld kB over %d streams\n", before.threads, after.threads,
              before.rss_kb, after.rss_kb, kChurnBatches * kBatch);
  ASSERT_EQ(session.finish(), 0) << session.log();
  EXPECT_GT(before.threads, 0);
  EXPECT_EQ(after.threads, before.threads);
  EXPECT_LE(after.rss_kb, before.rss_kb + kRssSlackKb);
  const auto& stats = session.stats();
  EXPECT_EQ(stats.value("streams", 0), next) << session.log();
  EXPECT_EQ(stats.value("runs_ended_end_of_stream", 0), next / 2);
  EXPECT_EQ(stats.value("runs_ended_idle", 0), next / 2);
  EXPECT_EQ(stats.value("refused_frames", -1), 0);
  EXPECT_EQ(stats.value("dds_rejected", -1), 0);
  EXPECT_EQ(stats.value("streams_open", -1), 0);
  EXPECT_LE(stats.value("streams_peak", 1000), 256);
}

}  // namespace
