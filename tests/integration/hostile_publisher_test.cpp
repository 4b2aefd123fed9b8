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
// And one peer doing every hostile thing of issue 9 at once, beside a good stream (domain 212):
// over-long keys, a frame of 100,000 detections, a 1e200 box, duplicate, backward and absurd
// frame numbers, more names than --max-streams, and 300 short-lived streams. cort-tracker stays
// up, counts each case where it says it does, and the good stream is cort-track's, byte for byte.
//
// Domains 210 to 212. Every process started is stopped and reaped by the Child destructor.

#include <sys/types.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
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

// The peers of the pipeline tests: a good one writing as cort-replay does (embeddings, then
// detections with the class table), and a hostile one writing the unbounded types, in a
// participant of its own (a participant holds one type support per type name).
struct Peers {
  explicit Peers(int domain)
      : good("hostile_publisher_test_good", domain),
        embeddings(good, cort::dds::topic::kEmbeddings, cort::dds::embeddingsQos()),
        detections(good, cort::dds::topic::kDetections, cort::dds::detectionsQos()),
        hostile("hostile_publisher_test_hostile", domain),
        long_keys(hostile, cort::dds::topic::kDetections, cort::dds::detectionsQos()),
        long_track_keys(hostile, cort::dds::topic::kTracks, cort::dds::tracksQos()) {}

  // Every writer matched: the recorder's tracks reader, then the tracker's inputs (it subscribes
  // to them once the recorder listens, --wait-subscribers 1).
  ::testing::AssertionResult matched(Child& record, Child& tracker) {
    if (!long_track_keys.waitForReaders(1, 30s)) return ::testing::AssertionFailure() << record.log();
    if (!detections.waitForReaders(1, 30s) || !embeddings.waitForReaders(1, 30s) || !long_keys.waitForReaders(1, 30s))
      return ::testing::AssertionFailure() << tracker.log();
    return ::testing::AssertionSuccess();
  }

  cort::dds::Participant good;
  cort::dds::Writer<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType> embeddings;
  cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections;
  cort::dds::Participant hostile;
  cort::dds::Writer<wide::DetectionFrame, HostileDetections> long_keys;
  cort::dds::Writer<wide::TrackFrame, HostileTracks> long_track_keys;
};

// A detection frame and a track frame whose streams are 300 bytes, past the IDL's bound of 80.
wide::DetectionFrame longDetections() {
  wide::DetectionFrame f;
  f.stream(std::string(300, 'd'));
  f.class_names(syntheticClasses().names());
  wide::Detection d;
  d.score(0.9f);
  d.box().x2(10.0);
  d.box().y2(10.0);
  f.detections({d});
  return f;
}
wide::TrackFrame longTracks() {
  wide::TrackFrame f;
  f.stream(std::string(300, 't'));
  return f;
}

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

  Peers peers(kDomain);
  ASSERT_TRUE(peers.matched(record, tracker));
  auto& embeddings = peers.embeddings;
  auto& detections = peers.detections;
  auto& bad_detections = peers.long_keys;
  auto& bad_tracks = peers.long_track_keys;
  wide::DetectionFrame bad_frame = longDetections();
  wide::TrackFrame bad_track = longTracks();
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

// A process's thread count, from /proc/PID/status.
long threadsOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("Threads:", 0) == 0) return std::stol(line.substr(8));
  return -1;
}

// Waits until `file` holds exactly `expected`, at most `timeout`.
bool waitForContent(const fs::path& file, const std::string& expected, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (fs::exists(file, ec) && readFile(file) == expected) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

TEST(HostilePublisher, EveryCaseAtOnceIsCountedAndTheGoodStreamEqualsCortTrack) {
  constexpr int kDomain = 212;
  constexpr int kMaxStreams = 8, kNames = 20, kChurnStreams = 300;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("hostile-publisher");
  const auto seq = makeScene(dir / "scene", 120, 31);
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + sceneArgs(dir / "scene") + " -q -o " +
                                (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string expected = readFile(dir / "track.txt");

  // Streams never expire (--stream-timeout 0), so which names hold the 8 places is known at
  // every moment: the good stream, and the hostile ones until their end_of_stream. The recorder
  // records every stream; both stop on SIGINT once the good stream's file is complete.
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --max-streams 400" +
                   domainArg(kDomain) + statsArg(dir / "record.json"),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --wait-subscribers 1"
                    " --wait-timeout 30 --lossless --stream-timeout 0 --max-streams " + std::to_string(kMaxStreams) +
                    domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");

  Peers peers(kDomain);
  ASSERT_TRUE(peers.matched(record, tracker));
  auto& embeddings = peers.embeddings;
  auto& detections = peers.detections;
  auto& long_keys = peers.long_keys;
  auto& long_track_keys = peers.long_track_keys;

  const std::vector<std::string> names = syntheticClasses().names();
  // A frame of another stream, on the good writer (only its key and content are hostile).
  const auto frameOf = [&](const std::string& stream, std::int64_t number, std::vector<cort::Detection> dets) {
    cort::Frame f;
    f.number = number;
    f.detections = std::move(dets);
    cort::msg::DetectionFrame m = cort::dds::toDetectionsMessage(f, {stream, cort::dds::stampNs(), 1242, 375});
    m.class_names(names);
    return m;
  };
  const auto write = [&](const cort::msg::DetectionFrame& m) { ASSERT_TRUE(detections.write(m)); };
  const auto end = [&](const std::string& stream) {
    cort::msg::DetectionFrame m;
    m.stream(stream);
    m.end_of_stream(true);
    ASSERT_TRUE(detections.write(m));
    detections.unregisterWhenAcknowledged(m);
  };
  const cort::Detection one{0, 0.9f, cort::Box::fromXywh(100, 100, 40, 30)};

  wide::DetectionFrame long_frame = longDetections();
  wide::TrackFrame long_track = longTracks();
  std::uint64_t long_written = 0;
  long threads_before_churn = -1;
  int churned = 0;

  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const cort::Frame& frame = seq.frames[i];
    // Case 1: stream names past the IDL bound, every 10th frame, on both topics.
    if (i % 10 == 0) {
      long_frame.frame(frame.number);
      long_track.frame(frame.number);
      ASSERT_TRUE(long_keys.write(long_frame));
      ASSERT_TRUE(long_track_keys.write(long_track));
      ++long_written;
    }
    // Case 2: a frame of 100,000 detections, over limits.max_detections (4096).
    if (i == 10) {
      write(frameOf("big", 0, std::vector<cort::Detection>(100000, one)));
      end("big");
    }
    // Case 7: a finite box far outside any image.
    if (i == 20) {
      cort::msg::DetectionFrame m = frameOf("box", 0, {one});
      m.detections()[0].box().x2(1e200);
      write(m);
      end("box");
    }
    // Case 5: 0 1 2, 2 again (dropped), 1 (backwards: a restart), then 10^9 (a jump: a restart).
    if (i == 30) {
      for (const std::int64_t n : {0, 1, 2, 2, 1, 1000000000}) write(frameOf("order", n, {one}));
      end("order");
    }
    // Case 3: 20 names against 8 places, the good stream holding one: 7 admitted, 13 refused.
    if (i == 40)
      for (int n = 0; n < kNames; ++n) write(frameOf("name" + std::to_string(n), 0, {one}));
    if (i == 50)
      for (int n = 0; n < kNames; ++n) end("name" + std::to_string(n));
    // Case 4: 300 streams of two frames each, 10 beside each good frame, each ended.
    if (i == 60) {
      ASSERT_TRUE(detections.waitForAcknowledgments(30s));
      threads_before_churn = threadsOf(tracker.pid());
    }
    if (i >= 60 && churned < kChurnStreams) {
      for (int n = 0; n < 10; ++n, ++churned) {
        const std::string stream = "churn" + std::to_string(churned);
        write(frameOf(stream, 0, {one}));
        write(frameOf(stream, 1, {one}));
        end(stream);
      }
      // Unregistered once received: a peer that holds more names than the tracker's readers
      // have instances (4 x --max-streams) loses samples in DDS (counted: dds_rejected).
      ASSERT_TRUE(detections.waitForAcknowledgments(30s));
      detections.unregisterAcknowledged();
    }
    ASSERT_TRUE(embeddings.write(cort::dds::toEmbeddingsMessage(frame, "scene", "recorded")));
    cort::msg::DetectionFrame message =
        cort::dds::toDetectionsMessage(frame, {"scene", cort::dds::stampNs(), 1242, 375});
    message.class_names(names);
    ASSERT_TRUE(detections.write(message));
    if (i % 8 == 7) {
      ASSERT_TRUE(detections.waitForAcknowledgments(30s)) << tracker.log();  // within the history
    }
  }
  EXPECT_TRUE(detections.waitForAcknowledgments(30s));
  EXPECT_TRUE(embeddings.waitForAcknowledgments(30s));
  EXPECT_TRUE(long_keys.waitForAcknowledgments(30s));
  EXPECT_TRUE(long_track_keys.waitForAcknowledgments(30s));

  // The good stream, complete; then both stop as asked, having stayed up throughout.
  EXPECT_TRUE(waitForContent(dir / "out" / "scene.txt", expected, 60s)) << tracker.log() << record.log();
  const long threads_after_churn = threadsOf(tracker.pid());
  ASSERT_TRUE(tracker.running()) << tracker.log();
  ASSERT_TRUE(record.running()) << record.log();
  tracker.signal(SIGINT);
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  record.signal(SIGINT);
  ASSERT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), expected);

  const auto stats = readStats(dir / "tracker.json");
  const std::string log = tracker.log();
  // Case 1: every over-long key refused and counted, on both topics.
  EXPECT_EQ(long_written, 12u);
  EXPECT_EQ(count(stats, "refused_samples"), long_written);
  EXPECT_EQ(count(readStats(dir / "record.json"), "refused"), long_written);
  // Cases 2 and 7: one refused frame each, named by stream and frame, nothing else of theirs.
  EXPECT_EQ(count(stats, "invalid_frames"), 2u) << log;
  EXPECT_NE(log.find("100000 detections, more than limits.max_detections (4096)"), std::string::npos) << log;
  EXPECT_NE(log.find("detections[0].box.x2"), std::string::npos) << log;
  EXPECT_NE(log.find("(stream 'box')"), std::string::npos) << log;
  // Case 5: one duplicate, one jump, and the restarts they make.
  EXPECT_EQ(count(stats, "duplicate_frames"), 1u) << log;
  EXPECT_EQ(count(stats, "frame_jumps"), 1u) << log;
  EXPECT_EQ(count(stats, "runs_ended_restart"), 1u) << log;
  EXPECT_EQ(count(stats, "runs_ended_jump"), 1u) << log;
  EXPECT_NE(log.find("stream 'order' frame 2: the run's last frame number again, dropped"), std::string::npos) << log;
  // Case 3: the names beyond the limit, each refused once and named.
  EXPECT_EQ(count(stats, "refused_streams"), static_cast<std::uint64_t>(kNames - (kMaxStreams - 1))) << log;
  EXPECT_EQ(count(stats, "refused_frames"), static_cast<std::uint64_t>(kNames - (kMaxStreams - 1))) << log;
  EXPECT_NE(log.find("refused, this tracker holds its limit of 8 streams"), std::string::npos) << log;
  EXPECT_EQ(count(stats, "dds_rejected"), 0u);
  // Case 4: the churn left the threads where they were.
  EXPECT_GT(threads_before_churn, 0);
  EXPECT_EQ(threads_after_churn, threads_before_churn);
  // Every stream tracked was started once; the 300 churned ones were tracked to the end.
  EXPECT_EQ(count(stats, "streams_peak"), static_cast<std::uint64_t>(kMaxStreams)) << stats.dump();
  // Tracked: the good stream's 120, 'order''s 0 1 2 1 10^9, 7 names, and 300 x 2 churned.
  EXPECT_EQ(count(stats, "frames"), seq.frames.size() + 5 + (kMaxStreams - 1) + 2 * kChurnStreams) << stats.dump();
  int churn_files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "out"))
    churn_files += entry.path().filename().string().rfind("churn", 0) == 0;
  EXPECT_EQ(churn_files, kChurnStreams);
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
  cort::dds::Participant participant("hostile_publisher_test", kDomain);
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
