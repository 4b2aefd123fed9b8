// cort-record writes what arrives, one file per run of a stream:
//  - a stream whose publisher restarts (frame numbers going back) through cort-tracker: two runs,
//    OUT/cam0.txt and OUT/cam0+2.txt, each cort-track's file for its part, byte for byte;
//  - TrackFrames published here: a gap in the frame numbers is written as a gap and reported
//    (the largest, with its first and last missing frame), a repeated frame is ignored and
//    counted, a frame number going back (a restarted tracker) starts a new file, and an
//    end_of_stream TrackFrame closes the file;
//  - cort-replay of two sequences -> cort-tracker -> cort-record: each file is closed by its
//    stream's end of stream, as the replay goes, and equals cort-track's.
// Figures come from each process's --stats JSON. Start-up order comes from the processes' own
// waits (cort-tracker --wait-subscribers 1, cort-replay's wait for the tracker).
//
// DDS domains 195, 196, 197.

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/presets.hpp"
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

using Child = cort::testing::ChildProcess;

std::string recordCommand(const fs::path& dir, int domain) {
  return std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + domainArg(domain) +
         statsArg(dir / "record.json");
}

std::string trackerCommand(const fs::path& dir, int domain) {
  return std::string(CORT_TRACKER_BIN) + " -q -c synthetic --wait-subscribers 1 --wait-timeout 30 --idle-timeout 3" +
         domainArg(domain) + statsArg(dir / "tracker.json");
}

// cort-track's result file for a detections file (IoU-only, as a tracker without --embeddings).
std::string cortTrack(const fs::path& detections, const fs::path& out) {
  const auto r = runCommand(std::string(CORT_TRACK_BIN) + " " + detections.string() + " -c synthetic -q -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return readFile(out);
}

// The recorder, once everything it is sent was acknowledged: SIGINT, exit 0, its --stats.
nlohmann::json stopRecorder(Child& record, const fs::path& dir) {
  record.signal(SIGINT);
  EXPECT_EQ(record.wait(20s), 0) << record.log();
  return readStats(dir / "record.json");
}

TEST(RecordRuns, ARestartedStreamsRunsGoToTwoFilesEachCortTracks) {
  constexpr int kDomain = 195;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("record-runs-restart");
  const auto a = makeScene(dir / "a", 80, 61);
  const auto b = makeScene(dir / "b", 70, 62);  // numbered from 0 again: the publisher restarted
  ASSERT_EQ(b.frames.front().number, 0);
  Child record(recordCommand(dir, kDomain), dir / "record.log");
  Child tracker(trackerCommand(dir, kDomain), dir / "tracker.log");
  {
    cort::dds::Participant participant("record_runs_test", kDomain);
    cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections(
        participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
    ASSERT_TRUE(detections.waitForReaders(1, 30s)) << tracker.log() << record.log();
    for (const auto* seq : {&a, &b})
      for (const cort::Frame& f : seq->frames) {
        cort::Frame plain = f;
        plain.embeddings.resize(0, 0);
        ASSERT_TRUE(detections.write(cort::dds::toDetectionsMessage(plain, {"cam0", 1, 1242, 375})));
      }
    cort::msg::DetectionFrame end;
    end.stream("cam0");
    end.end_of_stream(true);
    ASSERT_TRUE(detections.write(end));
    ASSERT_TRUE(detections.waitForAcknowledgments(30s));
    ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();  // after the recorder acknowledged its tracks
  }
  const auto stats = stopRecorder(record, dir);
  EXPECT_EQ(readFile(dir / "out" / "cam0.txt"), cortTrack(dir / "a" / "detections.txt", dir / "track-a.txt"));
  EXPECT_EQ(readFile(dir / "out" / "cam0+2.txt"), cortTrack(dir / "b" / "detections.txt", dir / "track-b.txt"));
  EXPECT_EQ(stats["streams"]["cam0"]["run"], 0) << stats.dump(1);
  EXPECT_EQ(stats["streams"]["cam0"]["closed"], "end_of_stream");
  EXPECT_EQ(stats["streams"]["cam0"]["frames"], 80);
  EXPECT_EQ(stats["streams"]["cam0+2"]["run"], 1);
  EXPECT_EQ(stats["streams"]["cam0+2"]["closed"], "end_of_stream");
  EXPECT_EQ(stats["streams"]["cam0+2"]["output"], (dir / "out" / "cam0+2.txt").string());
  EXPECT_EQ(count(stats, "closed_end_of_stream"), 2u);
  EXPECT_EQ(count(stats, "gaps"), 0u);
  EXPECT_EQ(count(stats, "repeated"), 0u);
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "runs_ended_restart"), 1u);
  EXPECT_EQ(count(tracked, "runs_ended_end_of_stream"), 1u);
}

TEST(RecordRuns, GapsAreWrittenAsGapsRepeatsIgnoredAndARestartedTrackerStartsAFile) {
  constexpr int kDomain = 196;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("record-runs-gaps");
  const auto seq = makeScene(dir / "scene", 60, 63);
  Child record(recordCommand(dir, kDomain), dir / "record.log");
  const auto config = syntheticTrackerConfig();
  std::ostringstream first, second;  // the rows each file must hold
  {
    cort::dds::Participant participant("record_runs_test", kDomain);
    // The configuration, as cort-tracker publishes it: the recorder's class names.
    const auto published = cort::dds::pipelineConfig(config.tracker, config.mode);
    const std::uint64_t fingerprint = cort::config::configFingerprint(published);
    cort::dds::Writer<cort::msg::TrackerConfiguration, cort::msg::TrackerConfigurationPubSubType> configuration(
        participant, cort::dds::topic::kTrackerConfig, cort::dds::trackerConfigQos());
    ASSERT_TRUE(configuration.write(cort::dds::toConfigurationMessage(published, "record_runs_test")));
    cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(
        participant, cort::dds::topic::kTracks, cort::dds::tracksQos());
    ASSERT_TRUE(writer.waitForReaders(1, 30s)) << record.log();
    const auto send = [&](const cort::FrameResult& result, std::ostringstream* rows) {
      auto message = cort::dds::toTracksMessage(result, "cam0", 1, false, config.tracker.output);
      message.config_fingerprint(fingerprint);
      ASSERT_TRUE(writer.write(message));
      if (rows == nullptr) return;
      std::vector<cort::TrackReport> reported;
      for (const auto& t : cort::dds::toFrameResult(message).tracks)
        if (cort::isReported(t, config.tracker.output)) reported.push_back(t);
      cort::io::writeKittiResults(*rows, result.frame, reported, syntheticClasses());
    };
    cort::Tracker tracker(config.tracker);
    for (const cort::Frame& f : seq.frames) {
      const cort::FrameResult& r = tracker.step(f);
      if (f.number >= 30 && f.number < 35) continue;  // a gap of 5: never published
      send(r, &first);
      if (f.number == 49) send(r, nullptr);  // the same frame again: ignored
    }
    // A restarted tracker (its frame numbers go back, same run number): a new file.
    cort::Tracker restarted(config.tracker);
    cort::FrameResult last;
    for (std::size_t k = 0; k < 10; ++k) {
      last = restarted.step(seq.frames[k]);
      send(last, &second);
    }
    // The end of that run: all its tracks Deleted (no rows).
    cort::FrameResult end = last;
    for (auto& t : end.tracks) t.state = cort::TrackState::Deleted;
    auto end_message = cort::dds::toTracksMessage(end, "cam0", 1, false, config.tracker.output);
    end_message.end_of_stream(true);
    end_message.config_fingerprint(fingerprint);
    ASSERT_TRUE(writer.write(end_message));
    ASSERT_TRUE(writer.waitForAcknowledgments(30s));
    // The configuration too, before its writer goes: the recorder may not have matched it yet.
    ASSERT_TRUE(configuration.waitForReaders(1, 30s));
    ASSERT_TRUE(configuration.waitForAcknowledgments(30s));
  }
  const auto stats = stopRecorder(record, dir);
  EXPECT_EQ(readFile(dir / "out" / "cam0.txt"), first.str());
  EXPECT_EQ(readFile(dir / "out" / "cam0+2.txt"), second.str());
  EXPECT_EQ(count(stats, "frames"), 55u + 10u) << stats.dump(1);
  EXPECT_EQ(count(stats, "repeated"), 1u);
  EXPECT_EQ(count(stats, "gaps"), 1u);
  EXPECT_EQ(count(stats, "missing_frames"), 5u);
  EXPECT_EQ(stats["largest_gap"]["stream"], "cam0");
  EXPECT_EQ(stats["largest_gap"]["first"], 30);
  EXPECT_EQ(stats["largest_gap"]["last"], 34);
  EXPECT_EQ(stats["streams"]["cam0"]["gaps"], 1);
  EXPECT_EQ(stats["streams"]["cam0"]["closed"], "restart");
  EXPECT_EQ(stats["streams"]["cam0+2"]["closed"], "end_of_stream");
  EXPECT_EQ(stats["streams"]["cam0+2"]["gaps"], 0);
  EXPECT_EQ(count(stats, "closed_restart"), 1u);
  EXPECT_EQ(count(stats, "closed_end_of_stream"), 1u);
  EXPECT_EQ(count(stats, "closed_exit"), 0u);
}

TEST(RecordRuns, AReplayOfTwoSequencesClosesEachFileAsItEnds) {
  constexpr int kDomain = 197;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("record-runs-replay");
  makeScene(dir / "a", 60, 64);
  makeScene(dir / "b", 50, 65);
  fs::create_directories(dir / "seqs");
  fs::copy_file(dir / "a" / "detections.txt", dir / "seqs" / "0000.txt");
  fs::copy_file(dir / "b" / "detections.txt", dir / "seqs" / "0001.txt");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + (dir / "seqs").string() + " -c synthetic -q -o " +
                                (dir / "track").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  Child record(recordCommand(dir, kDomain), dir / "record.log");
  Child tracker(trackerCommand(dir, kDomain), dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + (dir / "seqs").string() +
                                 " -c synthetic -q --max-speed --wait-timeout 30" + domainArg(kDomain) +
                                 statsArg(dir / "replay.json"));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  const auto stats = stopRecorder(record, dir);
  for (const char* s : {"0000", "0001"}) {
    SCOPED_TRACE(s);
    EXPECT_EQ(readFile(dir / "out" / (std::string(s) + ".txt")), readFile(dir / "track" / (std::string(s) + ".txt")));
    EXPECT_EQ(stats["streams"][s]["closed"], "end_of_stream") << stats.dump(1);
  }
  EXPECT_EQ(count(stats, "closed_end_of_stream"), 2u);
  EXPECT_EQ(count(stats, "closed_exit"), 0u);
  EXPECT_EQ(count(readStats(dir / "replay.json"), "ends"), 2u);
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "runs_ended_end_of_stream"), 2u);
  EXPECT_EQ(count(tracked, "streams"), 2u);
}

}  // namespace
