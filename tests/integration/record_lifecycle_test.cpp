// cort-record holds nothing back and loses nothing it was given (tools/cort-record/README.md):
//  - what arrived is in the file while the recorder runs, so a SIGKILL loses none of it; a frame
//    whose configuration never comes is given up within 2 s, while the recorder runs, and
//    counted;
//  - a restarted cort-tracker (a new cort/tracks writer; its run numbers and track ids start
//    again while the stream's frame numbers go on) gets a file of its own: ids never collide
//    within a file, and each file is what cort-track writes for its part. The old tracker's
//    file closes once idle (--stream-timeout).
//
// DDS domains 220, 221.

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/io/formats.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = ChildProcess;

std::string recordCommand(const fs::path& dir, int domain, const std::string& extra = "") {
  return std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + domainArg(domain) +
         statsArg(dir / "record.json") + extra;
}

// Waits until `file` holds exactly `text` (true), at most `timeout`.
bool waitForFile(const fs::path& file, const std::string& text, std::chrono::milliseconds timeout = 30s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (readFile(file) == text) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// The KITTI rows cort-record (and cort-track) writes for `result` of a tracker run with `config`.
void appendRows(std::ostringstream& rows, const cort::FrameResult& result, const cort::config::CortConfig& config) {
  std::vector<cort::TrackReport> reported;
  for (const auto& t : result.tracks)
    if (cort::isReported(t, config.tracker.output)) reported.push_back(t);
  cort::io::writeKittiResults(rows, result.frame, reported, syntheticClasses());
}

// The ids of the rows of a KITTI result file.
std::set<std::uint64_t> idsOf(const std::string& text) {
  std::set<std::uint64_t> ids;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    std::int64_t frame = 0;
    std::uint64_t id = 0;
    if (row >> frame >> id) ids.insert(id);
  }
  return ids;
}

TEST(RecordLifecycle, WhatArrivedIsInTheFileBeforeASigkillAndAMissingConfigurationIsGivenUpInTime) {
  constexpr int kDomain = 220;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("record-lifecycle-kill");
  const auto seq = makeScene(dir / "scene", 40, 111);
  Child record(recordCommand(dir, kDomain), dir / "record.log");
  const auto config = syntheticTrackerConfig();
  const auto published = cort::dds::pipelineConfig(config.tracker, config.mode);
  const std::uint64_t fingerprint = cort::config::configFingerprint(published);
  cort::dds::Participant participant("record_lifecycle_test", kDomain);
  cort::dds::Writer<cort::msg::TrackerConfiguration, cort::msg::TrackerConfigurationPubSubType> configuration(
      participant, cort::dds::topic::kTrackerConfig, cort::dds::trackerConfigQos());
  ASSERT_TRUE(configuration.write(cort::dds::toConfigurationMessage(published, "record_lifecycle_test")));
  cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(
      participant, cort::dds::topic::kTracks, cort::dds::tracksQos());
  ASSERT_TRUE(writer.waitForReaders(1, 30s)) << record.log();
  ASSERT_TRUE(configuration.waitForReaders(1, 30s)) << record.log();
  ASSERT_TRUE(configuration.waitForAcknowledgments(30s));

  std::ostringstream rows;
  cort::Tracker tracker(config.tracker);
  for (const cort::Frame& f : seq.frames) {
    const cort::FrameResult& r = tracker.step(f);
    if (f.number >= 10 && f.number < 13) continue;  // a gap: written as one, nothing waits for it
    auto message = cort::dds::toTracksMessage(r, "cam0", 1, false, config.tracker.output);
    message.config_fingerprint(fingerprint);
    ASSERT_TRUE(writer.write(message));
    appendRows(rows, r, config);
  }
  ASSERT_FALSE(rows.str().empty());
  // In the file while the recorder runs: nothing held for the gap, nothing left in a buffer.
  ASSERT_TRUE(waitForFile(dir / "out" / "cam0.txt", rows.str())) << record.log();

  // Frames whose configuration never comes (another fingerprint): given up while it runs.
  cort::Tracker other(config.tracker);
  for (const cort::Frame& f : seq.frames) {
    const cort::FrameResult& r = other.step(f);
    auto message = cort::dds::toTracksMessage(r, "cam1", 1, false, config.tracker.output);
    message.config_fingerprint(fingerprint + 1);
    ASSERT_TRUE(writer.write(message));
  }
  EXPECT_TRUE(waitForLog(record, "arrived (within 2000 ms), so its class names are unknown")) << record.log();

  record.signal(SIGKILL);
  EXPECT_EQ(record.wait(10s), -1);
  EXPECT_EQ(readFile(dir / "out" / "cam0.txt"), rows.str()) << "a SIGKILL lost what was written";
}

// cort-tracker A tracks cam0's frames 0..39 and is stopped; cort-tracker B (a new process, so a
// new cort/tracks writer) tracks frames 40..79 from its own first frame: run 0 again, ids from 1.
TEST(RecordLifecycle, ARestartedTrackerGetsAFileOfItsOwnSoIdsNeverCollideInAFile) {
  constexpr int kDomain = 221;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("record-lifecycle-restart");
  const auto seq = makeScene(dir / "scene", 80, 112);
  Child record(recordCommand(dir, kDomain, " --stream-timeout 2"), dir / "record.log");
  const auto trackerCommand = [&](const std::string& name) {
    return std::string(CORT_TRACKER_BIN) + " -q -c synthetic --wait-subscribers 1 --wait-timeout 30 --idle-timeout 3" +
           domainArg(kDomain) + statsArg(dir / (name + ".json"));
  };
  cort::dds::Participant participant("record_lifecycle_test", kDomain);
  cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections(
      participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  const auto publish = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k)
      ASSERT_TRUE(detections.write(cort::dds::toDetectionsMessage(seq.frames[k], {"cam0", 1, 1242, 375})));
    ASSERT_TRUE(detections.waitForAcknowledgments(30s));
  };
  {
    Child a(trackerCommand("a"), dir / "a.log");
    ASSERT_TRUE(detections.waitForReaders(1, 30s)) << a.log();
    publish(0, 40);
    a.signal(SIGINT);  // it waits for the recorder to acknowledge its tracks, then exits
    ASSERT_EQ(a.wait(30s), 0) << a.log();
  }
  for (auto deadline = std::chrono::steady_clock::now() + 30s; detections.matchedReaders() > 0;) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "tracker A's reader is still matched";
    std::this_thread::sleep_for(20ms);
  }
  Child b(trackerCommand("b"), dir / "b.log");
  ASSERT_TRUE(detections.waitForReaders(1, 30s)) << b.log();
  publish(40, 80);
  cort::msg::DetectionFrame end;
  end.stream("cam0");
  end.end_of_stream(true);
  ASSERT_TRUE(detections.write(end));
  ASSERT_TRUE(detections.waitForAcknowledgments(30s));
  ASSERT_EQ(b.wait(60s), 0) << b.log();
  ASSERT_TRUE(waitForLog(record, "cam0: no frame for 2 s, file closed")) << record.log();
  record.signal(SIGINT);
  ASSERT_EQ(record.wait(20s), 0) << record.log();

  // Each file is a fresh tracker's on its part (what cort-track writes for it), IoU-only as the
  // trackers ran (without --embeddings).
  const auto config = syntheticTrackerConfig();
  std::ostringstream first, second;
  cort::Tracker tracker_a(config.tracker), tracker_b(config.tracker);
  const auto asPublished = [&](std::size_t k) {
    return cort::dds::toFrame(cort::dds::toDetectionsMessage(seq.frames[k], {"cam0", 1, 1242, 375}));
  };
  for (std::size_t k = 0; k < 40; ++k) appendRows(first, tracker_a.step(asPublished(k)), config);
  for (std::size_t k = 40; k < 80; ++k) appendRows(second, tracker_b.step(asPublished(k)), config);
  const std::string a_file = readFile(dir / "out" / "cam0.txt"), b_file = readFile(dir / "out" / "cam0+2.txt");
  EXPECT_TRUE(a_file == first.str()) << "cam0.txt is not tracker A's part:\n" << a_file;
  EXPECT_TRUE(b_file == second.str()) << "cam0+2.txt is not tracker B's part:\n" << b_file;
  // Both trackers numbered from 1: in one file their ids would have collided.
  const auto a_ids = idsOf(a_file), b_ids = idsOf(b_file);
  std::vector<std::uint64_t> shared;
  std::set_intersection(a_ids.begin(), a_ids.end(), b_ids.begin(), b_ids.end(), std::back_inserter(shared));
  EXPECT_FALSE(shared.empty()) << "the test shows nothing";
  const auto stats = readStats(dir / "record.json");
  EXPECT_EQ(stats["streams"]["cam0"]["closed"], "idle") << stats.dump(1);
  EXPECT_EQ(stats["streams"]["cam0+2"]["closed"], "end_of_stream");
  EXPECT_EQ(stats["streams"]["cam0"]["run"], 0);
  EXPECT_EQ(stats["streams"]["cam0+2"]["run"], 0);
  EXPECT_EQ(count(stats, "closed_idle"), 1u);
  EXPECT_EQ(count(stats, "frames"), 80u);
}

}  // namespace
