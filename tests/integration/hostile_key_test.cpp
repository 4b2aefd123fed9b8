// A peer that writes what no CORT process can: stream names longer than the IDL's bound of 80
// bytes, with tests/support's unbounded copy of the IDL registered under CORT's type names.
// Before issue 9, a 300-byte stream killed cort-tracker and cort-record (the generated getKey
// threw in Fast DDS's receive thread). Now:
//  - cort-tracker and cort-record refuse each such sample (cort/dds/guarded_type.hpp), count it
//    (refused_samples, refused in --stats), log the 1st, 2nd, 4th..., and stay up; a good stream
//    written beside them by this process (as cort-replay writes one) is tracked and recorded as
//    cort-track writes it, byte for byte;
//  - a stream whose result file cannot be made is refused for that stream only: cort-record
//    counts its frames (unrecordable) and records the other streams.
//
// Domains 210 and 211. Every process started is stopped and reaped by the Child destructor.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/stamp.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"
#include "cort_unboundedPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = cort::testing::ChildProcess;
namespace wide = cort_unbounded::msg;
using Handle = eprosima::fastrtps::rtps::InstanceHandle_t;

// An unbounded generated type under CORT's type name. Its own getKey has a 255-byte key buffer
// and throws for a longer stream; a writer only needs some instance per stream (Fast DDS sends a
// reader no key hash unless it asks for inline QoS: the reader computes its own from the
// payload), so this one hashes the stream.
template <class Unbounded, const char* kName>
struct HostileType : Unbounded {
  HostileType() { this->setName(kName); }
  bool getKey(void* data, Handle* handle, bool) override {
    const std::size_t h = std::hash<std::string>()(static_cast<typename Unbounded::type*>(data)->stream());
    for (std::size_t i = 0; i < 16; ++i) handle->value[i] = static_cast<unsigned char>(h >> (8 * (i % 8))) ^ 0x5a;
    return true;
  }
};
constexpr char kDetectionFrame[] = "cort::msg::DetectionFrame";
constexpr char kTrackFrame[] = "cort::msg::TrackFrame";
using HostileDetections = HostileType<wide::DetectionFramePubSubType, kDetectionFrame>;
using HostileTracks = HostileType<wide::TrackFramePubSubType, kTrackFrame>;

// How many lines of `log` contain `text`.
std::size_t lines(const std::string& log, const std::string& text) {
  std::size_t n = 0;
  for (std::size_t at = log.find(text); at != std::string::npos; at = log.find(text, at + 1)) ++n;
  return n;
}

TEST(HostileKeys, OverlongStreamsAreRefusedAndCountedAndTheGoodStreamEqualsCortTrack) {
  constexpr int kDomain = 210;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("hostile-keys");
  const auto seq = makeScene(dir / "scene", 120, 29);
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + sceneArgs(dir / "scene") + " -q -o " +
                                (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());

  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --expect-frames " + frames +
                   domainArg(kDomain) + statsArg(dir / "record.json"),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 2000 --wait-subscribers 1"
                    " --wait-timeout 30 --frames " + frames + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");

  // The good stream, as cort-replay publishes it: embeddings first, then the detections with the
  // class table. The hostile writers in a participant of their own: a participant holds one type
  // support per type name.
  cort::dds::Participant good("hostile_key_test_good", kDomain);
  cort::dds::Writer<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType> embeddings(
      good, cort::dds::topic::kEmbeddings, cort::dds::embeddingsQos());
  cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections(
      good, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  cort::dds::Participant hostile("hostile_key_test_hostile", kDomain);
  cort::dds::Writer<wide::DetectionFrame, HostileDetections> bad_detections(hostile, cort::dds::topic::kDetections,
                                                                            cort::dds::detectionsQos());
  cort::dds::Writer<wide::TrackFrame, HostileTracks> bad_tracks(hostile, cort::dds::topic::kTracks,
                                                                cort::dds::tracksQos());
  // The tracker subscribes to its input once the recorder listens (--wait-subscribers 1).
  ASSERT_TRUE(bad_tracks.waitForReaders(1, 30s)) << record.log();
  ASSERT_TRUE(detections.waitForReaders(1, 30s)) << tracker.log();
  ASSERT_TRUE(embeddings.waitForReaders(1, 30s)) << tracker.log();
  ASSERT_TRUE(bad_detections.waitForReaders(1, 30s)) << tracker.log();

  wide::DetectionFrame bad_frame;
  bad_frame.stream(std::string(300, 'd'));
  bad_frame.class_names(syntheticClasses().names());
  wide::Detection d;
  d.score(0.9f);
  d.box().x2(10.0);
  d.box().y2(10.0);
  bad_frame.detections({d});
  wide::TrackFrame bad_track;
  bad_track.stream(std::string(300, 't'));
  std::uint64_t bad_written = 0;

  std::vector<std::string> names = syntheticClasses().names();
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const cort::Frame& frame = seq.frames[i];
    // Hostile samples alongside, acknowledged (received, and refused there) before the last
    // good frame, after which both processes stop.
    if (i % 10 == 0) {
      bad_frame.frame(frame.number);
      bad_track.frame(frame.number);
      ASSERT_TRUE(bad_detections.write(bad_frame));
      ASSERT_TRUE(bad_tracks.write(bad_track));
      ++bad_written;
    }
    if (i + 1 == seq.frames.size()) {
      ASSERT_TRUE(bad_detections.waitForAcknowledgments(30s)) << tracker.log();
      ASSERT_TRUE(bad_tracks.waitForAcknowledgments(30s)) << record.log();
    }
    ASSERT_TRUE(embeddings.write(cort::dds::toEmbeddingsMessage(frame, "scene", "recorded")));
    cort::msg::DetectionFrame message =
        cort::dds::toDetectionsMessage(frame, {"scene", cort::dds::stampNs(), 1242, 375});
    message.class_names(names);
    ASSERT_TRUE(detections.write(message));
    if (i % 64 == 63) {
      ASSERT_TRUE(detections.waitForAcknowledgments(30s));  // within the writer's history
    }
  }
  EXPECT_TRUE(detections.waitForAcknowledgments(30s));
  EXPECT_TRUE(embeddings.waitForAcknowledgments(30s));

  // Both stayed up, and stopped as asked: after every good frame.
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  ASSERT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << tracker.log() << record.log();

  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), seq.frames.size());
  EXPECT_EQ(count(tracked, "refused_samples"), bad_written);
  EXPECT_EQ(count(tracked, "invalid_frames"), 0u);
  EXPECT_EQ(count(tracked, "streams"), 1u);
  const auto recorded = readStats(dir / "record.json");
  EXPECT_EQ(count(recorded, "frames"), seq.frames.size());
  EXPECT_EQ(count(recorded, "refused"), bad_written);
  EXPECT_EQ(count(recorded, "invalid"), 0u);
  EXPECT_EQ(recorded["streams"].size(), 1u);

  // Each refusal names its topic and what was wrong; 12 refusals make 4 lines (1st, 2nd, 4th, 8th).
  ASSERT_EQ(bad_written, 12u);
  const std::string tracker_log = tracker.log(), record_log = record.log();
  EXPECT_EQ(lines(tracker_log, "cort/detections: refused a sample: stream is 300 bytes, longer than its bound of 80"),
            4u)
      << tracker_log;
  EXPECT_EQ(lines(record_log, "cort/tracks: refused a sample: stream is 300 bytes, longer than its bound of 80"), 4u)
      << record_log;
  EXPECT_NE(record_log.find("12 samples refused"), std::string::npos) << record_log;
}

TEST(HostileKeys, AStreamWhoseFileCannotBeMadeIsRefusedAloneAndTheOthersAreRecorded) {
  constexpr int kDomain = 211;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("unrecordable-stream");
  // "blocked.txt" is a folder: the stream "blocked" has no file to write.
  fs::create_directories(dir / "out" / "blocked.txt");
  constexpr int kFrames = 20;
  Child record(std::string(CORT_RECORD_BIN) + " -q --format mot -o " + (dir / "out").string() + " --expect-frames " +
                   std::to_string(kFrames) + domainArg(kDomain) + statsArg(dir / "record.json"),
               dir / "record.log");
  cort::dds::Participant participant("hostile_key_test", kDomain);
  cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(participant, cort::dds::topic::kTracks,
                                                                                  cort::dds::tracksQos());
  ASSERT_TRUE(writer.waitForReaders(1, 30s)) << record.log();
  cort::TrackerConfig config;
  config.classes = {"Car"};
  config.lifecycle.in_patience = 0;
  const auto framesOf = [&](const std::string& stream) {
    cort::Tracker tracker(config);
    for (int f = 0; f < kFrames; ++f) {
      cort::Frame frame;
      frame.number = f;
      frame.detections = {{0, 0.9f, cort::Box::fromXywh(100 + f, 50, 40, 30)}};
      ASSERT_TRUE(writer.write(cort::dds::toTracksMessage(tracker.step(frame), stream, 0, false, config.output)));
    }
    ASSERT_TRUE(writer.waitForAcknowledgments(30s));
  };
  framesOf("blocked");  // first: received and refused before the recorder has its kFrames
  framesOf("cam0");
  ASSERT_EQ(record.wait(30s), 0) << record.log();

  const auto stats = readStats(dir / "record.json");
  EXPECT_EQ(count(stats, "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(count(stats, "unrecordable"), static_cast<std::uint64_t>(kFrames));
  ASSERT_EQ(stats["streams"].size(), 1u);
  EXPECT_EQ(stats["streams"]["cam0"]["rows"], kFrames);
  EXPECT_TRUE(fs::is_directory(dir / "out" / "blocked.txt"));
  const std::string log = record.log();
  // 20 refusals, 5 lines (1st, 2nd, 4th, 8th, 16th), each naming the stream and the frame.
  EXPECT_EQ(lines(log, "stream 'blocked' frame "), 5u) << log;
  EXPECT_NE(log.find("stream 'blocked' frame 0: cannot be recorded"), std::string::npos) << log;
}

}  // namespace
