// cort-replay and cort-record as separate processes, each checked against this test process as
// the other end of the DDS link (no tracker process in between; pipeline_test.cpp has those):
//  - cort-replay --max-speed delivers every frame of a synthetic scene, in order, complete (no
//    loss on RELIABLE), with its embeddings, then the stream's end_of_stream message;
//  - cort-replay's frames carry its class table (DetectionFrame.class_names);
//  - cort-record writes, from Tracks (and the configuration, as cort-tracker publishes it)
//    published here by an in-process cort::Tracker, the result file cort-track writes for the
//    same scene, byte for byte;
//  - cort-ping measures one hop; the example subscriber receives tracks.
// Figures are read from each process's --stats JSON.
//
// Each test has its own DDS domain (111, 112, 113, 118, 125). Every process started is stopped
// and reaped by the Child destructor, also when an assertion fails.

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

TEST(ReplayRecordCli, HelpAndExitCodes) {
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " --help");
  EXPECT_EQ(replay.exit_code, 0);
  for (const char* word : {"--rate", "--speed", "--max-speed", "--reliability", "--domain", "--wait-subscribers",
                           "--wait-timeout", "--stream", "--image-size", "--embeddings", "--config", "pointrcnn"})
    EXPECT_NE(replay.output.find(word), std::string::npos) << word;
  const auto record = runCommand(std::string(CORT_RECORD_BIN) + " --help");
  EXPECT_EQ(record.exit_code, 0);
  for (const char* word : {"--output", "--format", "--echo", "--count", "--idle-timeout", "--expect-frames",
                           "--latency", "--stats", "--domain", "--busy-poll"})
    EXPECT_NE(record.output.find(word), std::string::npos) << word;
  const auto tracker = runCommand(std::string(CORT_TRACKER_BIN) + " --help");
  EXPECT_EQ(tracker.exit_code, 0);
  for (const char* word : {"--wait-subscribers", "--lossless", "--busy-poll", "--remote-groups", "--embeddings"})
    EXPECT_NE(tracker.output.find(word), std::string::npos) << word;
  EXPECT_EQ(runCommand(std::string(CORT_TRACKER_BIN) + " --wait-subscribers -1").exit_code, 2);

  EXPECT_EQ(runCommand(std::string(CORT_REPLAY_BIN)).exit_code, 2);
  EXPECT_EQ(runCommand(std::string(CORT_REPLAY_BIN) + " x --speed 0").exit_code, 2);
  EXPECT_EQ(runCommand(std::string(CORT_REPLAY_BIN) + " x --reliability sometimes").exit_code, 2);
  EXPECT_EQ(runCommand(std::string(CORT_REPLAY_BIN) + " x --image-size 12").exit_code, 2);
  EXPECT_EQ(runCommand(std::string(CORT_REPLAY_BIN) + " x --domain 300").exit_code, 2);
  const auto missing = runCommand(std::string(CORT_REPLAY_BIN) + " /nonexistent/dets.txt --wait-subscribers 0");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("/nonexistent/dets.txt"), std::string::npos) << missing.output;
  EXPECT_EQ(runCommand(std::string(CORT_RECORD_BIN)).exit_code, 2);  // -o is required
  EXPECT_EQ(runCommand(std::string(CORT_RECORD_BIN) + " -o /tmp/x --format csv").exit_code, 2);
  // The recorder takes the tracker's configuration: -c is refused, naming where it comes from.
  const auto configured = runCommand(std::string(CORT_RECORD_BIN) + " -o /tmp/x -c synthetic");
  EXPECT_EQ(configured.exit_code, 2);
  EXPECT_NE(configured.output.find("cort/tracker_config"), std::string::npos) << configured.output;
}

TEST(ReplayRecord, ReplayMaxSpeedDeliversEveryFrameInOrder) {
  constexpr int kDomain = 111;
  const fs::path dir = cort::testing::scratchDir("replay");
  const auto seq = makeScene(dir / "scene", 600, 7);
  ASSERT_EQ(seq.frames.size(), 600u);

  cort::dds::Participant participant("replay_record_test", kDomain);
  // Deep queues: this test must see every sample DDS delivers, however late it takes them.
  cort::dds::Reader<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections(
      participant, cort::dds::topic::kDetections, cort::dds::detectionsQos(), 100000);
  cort::dds::Reader<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType> embeddings(
      participant, cort::dds::topic::kEmbeddings, cort::dds::embeddingsQos(), 100000);

  Child replay(std::string(CORT_REPLAY_BIN) + " " + (dir / "scene" / "detections.txt").string() + " -e " +
                   (dir / "scene" / "embeddings.csv").string() +
                   " -c synthetic --max-speed --stream cam0 --image-size 640x480" + domainArg(kDomain) +
                   statsArg(dir / "replay.json"),
               dir / "replay.log");
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const auto d = detections.take(20s);
    ASSERT_TRUE(d) << "frame " << i << " never arrived\n" << replay.log();
    const auto e = embeddings.take(5s);
    ASSERT_TRUE(e) << "embeddings of frame " << i << " never arrived";
    const cort::Frame& frame = seq.frames[i];
    ASSERT_EQ(d->frame(), frame.number);
    ASSERT_EQ(d->stream(), "cam0");
    EXPECT_EQ(d->class_names(), syntheticClasses().names());
    EXPECT_EQ(d->width(), 640u);
    EXPECT_EQ(d->height(), 480u);
    EXPECT_GT(d->stamp_ns(), 0);
    ASSERT_EQ(d->detections().size(), frame.detections.size()) << "frame " << frame.number;
    ASSERT_EQ(e->frame(), frame.number);
    const cort::Frame back = cort::dds::toFrame(*d, &*e);
    ASSERT_EQ(back.embeddings.rows(), frame.embeddings.rows());
    ASSERT_EQ(back.embeddings.cols(), frame.embeddings.cols());
    for (std::size_t k = 0; k < frame.detections.size(); ++k) {
      EXPECT_EQ(back.detections[k].class_id, frame.detections[k].class_id);
      EXPECT_NEAR(back.detections[k].box.x1, frame.detections[k].box.x1, 1e-3);
    }
  }
  // After the sequence, its end (no detections): the tracker ends the stream's run.
  const auto end = detections.take(20s);
  ASSERT_TRUE(end) << "no end_of_stream message\n" << replay.log();
  EXPECT_TRUE(end->end_of_stream());
  EXPECT_EQ(end->stream(), "cam0");
  EXPECT_TRUE(end->detections().empty());
  EXPECT_FALSE(detections.take(200ms)) << "more frames than the scene has";
  EXPECT_EQ(detections.dropped(), 0u);
  ASSERT_EQ(replay.wait(30s), 0) << replay.log();
  const auto stats = readStats(dir / "replay.json");
  EXPECT_EQ(stats["tool"], "cort-replay");
  EXPECT_EQ(count(stats, "frames"), 600u);
  EXPECT_EQ(count(stats, "ends"), 1u);
  EXPECT_FALSE(stats["interrupted"].get<bool>());
  ASSERT_EQ(stats["streams"].size(), 1u);
  EXPECT_EQ(stats["streams"][0]["stream"], "cam0");
}

TEST(ReplayRecord, RecordWritesWhatCortTrackWrites) {
  constexpr int kDomain = 112;
  const fs::path dir = cort::testing::scratchDir("record");
  const auto seq = makeScene(dir / "scene", 200, 11);
  const auto track =
      runCommand(std::string(CORT_TRACK_BIN) + " " + sceneArgs(dir / "scene") + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;

  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + " --expect-frames " +
                   std::to_string(seq.frames.size()) + " --latency --stats " + (dir / "stats.json").string() +
                   domainArg(kDomain),
               dir / "record.log");

  const auto config = cort::testing::syntheticTrackerConfig();
  cort::Tracker tracker(config.tracker);
  // What the in-process tracker writes directly, and after the trip through msg::TrackFrame.
  std::ostringstream direct, wire;
  {
    cort::dds::Participant participant("replay_record_test", kDomain);
    // The configuration, as cort-tracker publishes it: the recorder's class names.
    const auto published = cort::dds::pipelineConfig(config.tracker, config.mode);
    cort::dds::Writer<cort::msg::TrackerConfiguration, cort::msg::TrackerConfigurationPubSubType> configuration(
        participant, cort::dds::topic::kTrackerConfig, cort::dds::trackerConfigQos());
    ASSERT_TRUE(configuration.write(cort::dds::toConfigurationMessage(published, "replay_record_test")));
    cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(participant, cort::dds::topic::kTracks,
                                                                            cort::dds::tracksQos());
    ASSERT_TRUE(writer.waitForReaders(1, 20s)) << "cort-record never matched\n" << record.log();
    for (const cort::Frame& frame : seq.frames) {
      const cort::FrameResult& result = tracker.step(frame);
      const auto stamp = std::chrono::steady_clock::now().time_since_epoch();
      auto message = cort::dds::toTracksMessage(
          result, "scene", std::chrono::duration_cast<std::chrono::nanoseconds>(stamp).count(), false, config.tracker.output);
      message.config_fingerprint(cort::config::configFingerprint(published));
      ASSERT_TRUE(writer.write(message));
      std::vector<cort::TrackReport> rows, wire_rows;
      for (const auto& t : result.tracks)
        if (cort::isReported(t, config.tracker.output)) rows.push_back(t);
      for (const auto& t : cort::dds::toFrameResult(message).tracks)
        if (cort::isReported(t, config.tracker.output)) wire_rows.push_back(t);
      cort::io::writeKittiResults(direct, frame.number, rows, syntheticClasses());
      cort::io::writeKittiResults(wire, frame.number, wire_rows, syntheticClasses());
    }
    EXPECT_TRUE(writer.waitForAcknowledgments(20s));
    ASSERT_EQ(record.wait(30s), 0) << record.log();
  }
  // The in-process tracker is cort-track, byte for byte (synthetic: no offline refinement)...
  EXPECT_EQ(direct.str(), readFile(dir / "track.txt"));
  // ... cort-record writes exactly what crossed the wire ...
  const fs::path recorded = dir / "out" / "scene.txt";
  ASSERT_TRUE(fs::exists(recorded)) << record.log();
  EXPECT_EQ(readFile(recorded), wire.str());
  // ... which is cort-track's file, byte for byte (msg::BoundingBox carries doubles).
  EXPECT_EQ(readFile(recorded), readFile(dir / "track.txt"));

  const auto stats = readStats(dir / "stats.json");
  EXPECT_EQ(stats["tool"], "cort-record");
  EXPECT_EQ(count(stats, "messages"), 200u);
  EXPECT_EQ(count(stats, "frames"), 200u);
  EXPECT_EQ(count(stats, "invalid"), 0u);
  EXPECT_EQ(stats["streams"]["scene"]["frames"], 200);
  EXPECT_EQ(stats["streams"]["scene"]["output"], recorded.string());
  EXPECT_EQ(stats["latency_us"]["count"], 200);
  EXPECT_GT(stats["latency_us"]["max"].get<double>(), 0.0);
}

// cort-ping: its options, and one real hop (publisher and forked subscriber processes).
TEST(CortPing, MeasuresOneHopAndRejectsBadOptions) {
  constexpr int kDomain = 125;
  const auto help = runCommand(std::string(CORT_PING_BIN) + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"--rate", "--count", "--detections", "--reliability", "--domain", "--json", "--busy-poll"})
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  EXPECT_EQ(runCommand(std::string(CORT_PING_BIN) + " --rate -1").exit_code, 2);
  EXPECT_EQ(runCommand(std::string(CORT_PING_BIN) + " --count 0").exit_code, 2);
  EXPECT_EQ(runCommand(std::string(CORT_PING_BIN) + " --reliability sometimes").exit_code, 2);
  const fs::path dir = cort::testing::scratchDir("cort-ping");
  const fs::path json = dir / "ping.json";
  const auto run = runCommand(std::string(CORT_PING_BIN) + " --rate 500 --count 200 --json " + json.string() +
                              domainArg(kDomain));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto stats = readStats(json);
  EXPECT_EQ(stats["tool"], "cort-ping");
  EXPECT_EQ(count(stats, "received"), 200u);
  EXPECT_EQ(count(stats, "lost"), 0u);
  EXPECT_GT(stats["latency_us"]["p50"].get<double>(), 0.0);
  EXPECT_GE(stats["latency_us"]["p99"].get<double>(), stats["latency_us"]["p50"].get<double>());
  EXPECT_GE(stats["latency_us"]["max"].get<double>(), stats["latency_us"]["p99"].get<double>());
}

TEST(ReplayRecord, RecordExitsCleanlyOnSigint) {
  constexpr int kDomain = 113;
  const fs::path dir = cort::testing::scratchDir("record-sigint");
  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + domainArg(kDomain) +
                   statsArg(dir / "record.json"),
               dir / "record.log");
  // The start-up line comes once the signal handlers are installed and the reader exists.
  ASSERT_TRUE(waitForLog(record, "recording cort/tracks")) << record.log();
  record.signal(SIGINT);
  EXPECT_EQ(record.wait(10s), 0) << record.log();
  const auto stats = readStats(dir / "record.json");
  EXPECT_EQ(count(stats, "messages"), 0u);
  EXPECT_TRUE(stats["streams"].empty());
}

// Another DDS application: the example subscriber, built on the IDL types and plain Fast DDS
// only, receives the tracks a tracker publishes.
TEST(ExampleSubscriber, ReceivesTracks) {
  constexpr int kDomain = 118;
  const fs::path dir = cort::testing::scratchDir("example-subscriber");
  Child subscriber(std::string(CORT_SUBSCRIBER_BIN) + " --count 5" + domainArg(kDomain), dir / "subscriber.log");
  cort::dds::Participant participant("example_subscriber_test", kDomain);
  cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(participant, cort::dds::topic::kTracks,
                                                                          cort::dds::tracksQos());
  ASSERT_TRUE(writer.waitForReaders(1, 20s)) << subscriber.log();
  cort::TrackerConfig config;
  config.classes = {"Car"};
  config.lifecycle.in_patience = 0;
  cort::Tracker tracker(config);
  for (int f = 0; f < 5; ++f) {
    cort::Frame frame;
    frame.number = f;
    frame.detections = {{0, 0.9f, cort::Box::fromXywh(100 + f, 50, 40, 30)}};
    ASSERT_TRUE(writer.write(cort::dds::toTracksMessage(tracker.step(frame), "cam0", 0, false, config.output)));
  }
  EXPECT_TRUE(writer.waitForAcknowledgments(10s));
  ASSERT_EQ(subscriber.wait(20s), 0) << subscriber.log();
  const std::string log = subscriber.log();
  for (int f = 0; f < 5; ++f) EXPECT_NE(log.find("cam0 " + std::to_string(f) + " 1"), std::string::npos) << log;
}

}  // namespace
