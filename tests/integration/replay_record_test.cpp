// cort-replay and cort-record as separate processes, each checked against this test process as
// the other end of the DDS link (there is no tracker process in between yet):
//  - cort-replay --max-speed delivers every frame of a synthetic scene, in order, complete (no
//    loss on RELIABLE), with its embeddings;
//  - cort-record writes, from Tracks published here by an in-process cort::Tracker, the result
//    file cort-track writes for the same scene (up to the float boxes on the wire).
//
// Each test has its own DDS domain (111, 112, ...). Every process started is stopped and reaped
// by the Child destructor, also when an assertion fails.

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/io/formats.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using cort::testing::readFile;
using cort::testing::runCommand;

namespace {

using Child = cort::testing::ChildProcess;

const cort::ClassNames& syntheticClasses() {
  static const cort::ClassNames classes({"Car", "Pedestrian", "Cyclist"});
  return classes;
}

// A synthetic KITTI-layout scene with embeddings: dir/detections.txt, dir/embeddings.csv.
cort::io::DetectionSequence makeScene(const fs::path& dir, int frames, int seed) {
  const auto r = runCommand(std::string(CORT_SYNTH_BIN) + " --frames " + std::to_string(frames) + " --seed " +
                            std::to_string(seed) + " --output " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  auto seq = cort::io::readKittiDetections((dir / "detections.txt").string(), syntheticClasses());
  cort::io::readEmbeddings((dir / "embeddings.csv").string(), seq);
  return seq;
}

std::string domainArg(int domain) { return " --domain " + std::to_string(domain); }

// The input arguments of cort-replay and cort-track for a makeScene folder: detections,
// embeddings and the synthetic preset.
std::string sceneArgs(const fs::path& scene) {
  return (scene / "detections.txt").string() + " -e " + (scene / "embeddings.csv").string() + " -c synthetic";
}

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
  EXPECT_EQ(runCommand(std::string(CORT_RECORD_BIN) + " -o /tmp/x -c no-such-preset").exit_code, 1);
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
                   " -c synthetic --max-speed --stream cam0 --image-size 640x480" + domainArg(kDomain),
               dir / "replay.log");
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    const auto d = detections.take(20s);
    ASSERT_TRUE(d) << "frame " << i << " never arrived\n" << replay.log();
    const auto e = embeddings.take(5s);
    ASSERT_TRUE(e) << "embeddings of frame " << i << " never arrived";
    const cort::Frame& frame = seq.frames[i];
    ASSERT_EQ(d->frame(), frame.number);
    ASSERT_EQ(d->stream(), "cam0");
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
  EXPECT_FALSE(detections.take(200ms)) << "more frames than the scene has";
  EXPECT_EQ(detections.dropped(), 0u);
  ASSERT_EQ(replay.wait(30s), 0) << replay.log();
  EXPECT_NE(replay.log().find("published 600 frames"), std::string::npos) << replay.log();
}

TEST(ReplayRecord, RecordWritesWhatCortTrackWrites) {
  constexpr int kDomain = 112;
  const fs::path dir = cort::testing::scratchDir("record");
  const auto seq = makeScene(dir / "scene", 200, 11);
  const std::string scene_args = (dir / "scene" / "detections.txt").string() + " -e " +
                                 (dir / "scene" / "embeddings.csv").string() + " -c synthetic -q";
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene_args + " -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;

  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + " -c synthetic --expect-frames " +
                   std::to_string(seq.frames.size()) + " --latency --stats " + (dir / "stats.json").string() +
                   domainArg(kDomain),
               dir / "record.log");

  auto config = cort::config::parseConfig(*cort::config::presetYaml("synthetic"), "preset synthetic");
  cort::applyMode(config.tracker, config.mode);
  cort::Tracker tracker(config.tracker);
  // What the in-process tracker writes directly, and after the trip through msg::TrackFrame.
  std::ostringstream direct, wire;
  {
    cort::dds::Participant participant("replay_record_test", kDomain);
    cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(participant, cort::dds::topic::kTracks,
                                                                            cort::dds::tracksQos());
    ASSERT_TRUE(writer.waitForReaders(1, 20s)) << "cort-record never matched\n" << record.log();
    for (const cort::Frame& frame : seq.frames) {
      const cort::FrameResult& result = tracker.step(frame);
      const auto stamp = std::chrono::steady_clock::now().time_since_epoch();
      const auto message = cort::dds::toTracksMessage(
          result, "scene", std::chrono::duration_cast<std::chrono::nanoseconds>(stamp).count(), false, config.tracker.output);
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

  const std::string log = record.log();
  EXPECT_NE(log.find("recorded 200 messages"), std::string::npos) << log;
  EXPECT_NE(log.find("latency us: p50"), std::string::npos) << log;
  const auto stats = nlohmann::json::parse(readFile(dir / "stats.json"));
  EXPECT_EQ(stats["messages"], 200);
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
  EXPECT_NE(run.output.find("200/200 messages"), std::string::npos) << run.output;
  const auto stats = nlohmann::json::parse(readFile(json));
  EXPECT_EQ(stats["received"].get<int>(), 200);
  EXPECT_GT(stats["latency_us"]["p50"].get<double>(), 0.0);
  EXPECT_GE(stats["latency_us"]["p99"].get<double>(), stats["latency_us"]["p50"].get<double>());
  EXPECT_GE(stats["latency_us"]["max"].get<double>(), stats["latency_us"]["p99"].get<double>());
}

TEST(ReplayRecord, RecordExitsCleanlyOnSigint) {
  constexpr int kDomain = 113;
  const fs::path dir = cort::testing::scratchDir("record-sigint");
  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + domainArg(kDomain),
               dir / "record.log");
  std::this_thread::sleep_for(1s);
  record.signal(SIGINT);
  EXPECT_EQ(record.wait(10s), 0) << record.log();
  EXPECT_NE(record.log().find("recorded 0 messages"), std::string::npos) << record.log();
}

}  // namespace

// The whole pipeline, as separate processes: cort-replay -> cort-tracker -> cort-record gives
// cort-track's file byte for byte, with the groups solved on one thread or on two.
TEST(Pipeline, ReplayTrackerRecordEqualsCortTrack) {
  const fs::path dir = cort::testing::scratchDir("pipeline");
  const auto seq = makeScene(dir / "scene", 150, 17);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());

  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const int domain = 113 + threads;  // 114, 115
    const fs::path out = dir / ("out" + std::to_string(threads));
    Child record(std::string(CORT_RECORD_BIN) + " -q -o " + out.string() + " -c synthetic --expect-frames " + frames +
                     domainArg(domain),
                 dir / ("record" + std::to_string(threads) + ".log"));
    Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 2000 --threads " +
                      std::to_string(threads) + " --set parallel_min_pairs=0 --frames " + frames + domainArg(domain),
                  dir / ("tracker" + std::to_string(threads) + ".log"));
    // Tracks are VOLATILE: give the tracker and the recorder time to discover each other before
    // the first frame (replay itself waits for the tracker's readers).
    std::this_thread::sleep_for(2s);
    const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --max-speed" + domainArg(domain));
    ASSERT_EQ(replay.exit_code, 0) << replay.output;
    EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
    EXPECT_EQ(record.wait(60s), 0) << record.log();
    EXPECT_EQ(readFile(out / "scene.txt"), readFile(dir / "track.txt")) << record.log() << tracker.log();
  }
}

// The same pipeline with the Car and Pedestrian groups solved by cort-solver processes (Cyclist
// stays local): the result is still cort-track's file byte for byte.
TEST(Pipeline, RemoteSolversGiveTheSameTracks) {
  constexpr int kDomain = 116;
  const auto help = runCommand(std::string(CORT_SOLVER_BIN) + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"--group", "--config", "--set", "--domain", "--quiet"})
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  EXPECT_EQ(runCommand(std::string(CORT_SOLVER_BIN)).exit_code, 2);  // --group is required
  const auto unknown = runCommand(std::string(CORT_SOLVER_BIN) + " --group Truck -c synthetic" + domainArg(kDomain));
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("Car, Pedestrian, Cyclist"), std::string::npos) << unknown.output;
  const fs::path dir = cort::testing::scratchDir("pipeline-remote");
  const auto seq = makeScene(dir / "scene", 150, 17);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());

  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain), dir / "car.log");
  Child pedestrian(std::string(CORT_SOLVER_BIN) + " --group Pedestrian -c synthetic" + domainArg(kDomain),
                   dir / "pedestrian.log");
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " -c synthetic --expect-frames " +
                   frames + domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car,Pedestrian"
                    " --solver-timeout-ms 5000 --wait-solvers 20 --frames " + frames + domainArg(kDomain),
                dir / "tracker.log");
  std::this_thread::sleep_for(2s);
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --max-speed" + domainArg(kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << tracker.log();
  const std::string log = tracker.log();
  EXPECT_NE(log.find("remote groups Car,Pedestrian"), std::string::npos) << log;
  EXPECT_NE(log.find("failovers 0"), std::string::npos) << log;
  EXPECT_EQ(log.find("remote_frames 0\n"), std::string::npos) << log;
  car.signal(SIGINT);
  pedestrian.signal(SIGINT);
  EXPECT_EQ(car.wait(10s), 0) << car.log();
  EXPECT_EQ(pedestrian.wait(10s), 0) << pedestrian.log();
  EXPECT_NE(car.log().find("solved " + frames + " frames"), std::string::npos) << car.log();
}

// SIGKILL the Car solver mid-run: the tracker fails over to a local solver and still outputs every
// frame, with valid rows and unique ids per frame.
// A SIGKILLed process cannot remove its shared-memory files. `fastdds shm clean` removes the
// data segments no live process uses, but not the port files (fastrtps_port<N> and their
// semaphores). Ports are numbered by domain (7400 + 250 x domain + offsets, RTPS's rule), and a
// test's domain is its own, so once every process of the test has exited (the Child
// destructors run first: this object is declared before them) the domain's port files are
// leftovers, and go.
struct ShmCleanup {
  explicit ShmCleanup(int domain) : domain(domain) {}
  ~ShmCleanup() {
    (void)std::system("fastdds shm clean >/dev/null 2>&1");
    const int first = 7400 + 250 * domain;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator("/dev/shm", ec)) {
      const std::string name = entry.path().filename().string();
      int port = 0;
      if (std::sscanf(name.c_str(), "fastrtps_port%d", &port) != 1 &&
          std::sscanf(name.c_str(), "sem.fastrtps_port%d", &port) != 1)
        continue;
      if (port >= first && port < first + 250) fs::remove(entry.path(), ec);
    }
  }
  int domain;
};

TEST(Pipeline, KillingARemoteSolverLosesNoFrame) {
  constexpr int kDomain = 117;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = cort::testing::scratchDir("pipeline-failover");
  const auto seq = makeScene(dir / "scene", 300, 23);
  ASSERT_EQ(seq.frames.size(), 300u);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());

  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain), dir / "car.log");
  Child pedestrian(std::string(CORT_SOLVER_BIN) + " --group Pedestrian -c synthetic" + domainArg(kDomain),
                   dir / "pedestrian.log");
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " -c synthetic --expect-frames " +
                   frames + domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car,Pedestrian"
                    " --solver-timeout-ms 500 --wait-solvers 20 --frames " + frames + domainArg(kDomain),
                dir / "tracker.log");
  std::this_thread::sleep_for(2s);
  Child replay(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --rate 100" + domainArg(kDomain), dir / "replay.log");
  std::this_thread::sleep_for(1s);
  car.signal(SIGKILL);
  ASSERT_EQ(replay.wait(60s), 0) << replay.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log() << tracker.log();

  const std::string log = tracker.log();
  EXPECT_NE(log.find("failover #1: group Car"), std::string::npos) << log;
  EXPECT_NE(log.find("frames " + frames), std::string::npos) << log;
  const fs::path recorded = dir / "out" / "scene.txt";
  ASSERT_TRUE(fs::exists(recorded)) << record.log();
  const auto tracks = cort::io::readKittiTracks(recorded.string());
  // Rows right up to the end: the last frames with detections have tracks.
  std::int64_t last = -1;
  std::map<std::int64_t, std::set<std::int64_t>> ids;
  for (const auto& row : tracks) {
    last = std::max<std::int64_t>(last, row.frame);
    EXPECT_TRUE(ids[row.frame].insert(row.id).second) << "id " << row.id << " twice in frame " << row.frame;
  }
  EXPECT_GE(last, seq.frames.back().number - 5) << log;
  EXPECT_GT(ids.size(), 200u);
  pedestrian.signal(SIGINT);
  EXPECT_EQ(pedestrian.wait(10s), 0) << pedestrian.log();
}

// Kill the Car solver, then start a new one: the tracker fails over to a local solver, hands the
// group back to the new solver once it is matched both ways, and still outputs every frame with
// unique ids (the group's tracks restart with new ids at each switch, never reusing one).
TEST(Pipeline, ASolverThatComesBackGetsItsGroupBack) {
  constexpr int kDomain = 119;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = cort::testing::scratchDir("pipeline-handback");
  const auto seq = makeScene(dir / "scene", 500, 29);
  ASSERT_EQ(seq.frames.size(), 500u);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());
  const std::string solver = std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain);

  auto car = std::make_unique<Child>(solver, dir / "car1.log");
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " -c synthetic --expect-frames " +
                   frames + domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car"
                    " --solver-timeout-ms 500 --wait-solvers 20 --wait-subscribers 1 --wait-timeout 20 --frames " +
                    frames + domainArg(kDomain),
                dir / "tracker.log");
  // 500 frames at 50 Hz: 10 s. Kill at about 1.5 s, a new solver at about 3 s; the hand-back
  // comes about 1.5 s (kHandBackDelay) after the new solver matched.
  Child replay(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --rate 50 --wait-timeout 30" + domainArg(kDomain),
               dir / "replay.log");
  const auto started = std::chrono::steady_clock::now();
  // Wait until frames flow (the replay waits for the whole chain first), then kill.
  while (readFile(dir / "car1.log").find("; active") == std::string::npos &&
         std::chrono::steady_clock::now() - started < 30s)
    std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(1500ms);
  car->signal(SIGKILL);
  std::this_thread::sleep_for(1500ms);
  Child car2(solver, dir / "car2.log");
  ASSERT_EQ(replay.wait(60s), 0) << replay.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log() << tracker.log();
  car.reset();

  const std::string log = tracker.log();
  EXPECT_NE(log.find("failover #1: group Car"), std::string::npos) << log;
  EXPECT_NE(log.find("hand-back #1: group Car"), std::string::npos) << log;
  EXPECT_NE(log.find("frames " + frames), std::string::npos) << log;
  EXPECT_EQ(log.find("handbacks 0\n"), std::string::npos) << log;
  const auto tracks = cort::io::readKittiTracks((dir / "out" / "scene.txt").string());
  std::map<std::int64_t, std::set<std::int64_t>> ids;
  std::map<std::int64_t, std::int64_t> first_frame_of;
  std::int64_t last = -1;
  for (const auto& row : tracks) {
    last = std::max<std::int64_t>(last, row.frame);
    EXPECT_TRUE(ids[row.frame].insert(row.id).second) << "id " << row.id << " twice in frame " << row.frame;
    first_frame_of.try_emplace(row.id, row.frame);
  }
  EXPECT_GE(last, seq.frames.back().number - 5) << log;
  EXPECT_GT(ids.size(), 400u);
  // The new solver really solved frames after the hand-back.
  car2.signal(SIGINT);
  EXPECT_EQ(car2.wait(10s), 0) << car2.log();
  const std::string car2_log = car2.log();
  EXPECT_EQ(car2_log.find("solved 0 frames"), std::string::npos) << car2_log;
  EXPECT_NE(car2_log.find("solved "), std::string::npos) << car2_log;
}

// A 3000-frame scene replayed at full speed into cort-tracker (plus `tracker_args`), whose tracks
// a slow subscriber in this process reads through a 16-sample queue, 0.5 ms per frame (about
// 2000 frames/s at best, a fifth of the tracker's pace). Back-pressure, if any, reaches the
// tracker after 16 + 1024 (reader history) frames.
struct SlowSubscriberRun {
  std::size_t published = 0;
  std::vector<std::int64_t> received;  // frame numbers, in arrival order
  std::uint64_t lost = 0, dropped = 0;
  int replay_exit = -1, tracker_exit = -1;
  std::string tracker_log;
};

SlowSubscriberRun runSlowSubscriber(int domain, const std::string& name, const std::string& tracker_args) {
  const fs::path dir = cort::testing::scratchDir(name);
  const auto seq = makeScene(dir / "scene", 3000, 31);
  SlowSubscriberRun run;
  run.published = seq.frames.size();
  cort::dds::Participant participant(name, domain);
  cort::dds::Reader<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> reader(participant, cort::dds::topic::kTracks,
                                                                          cort::dds::tracksQos(), 16);
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --wait-subscribers 1 --frames " +
                    std::to_string(seq.frames.size()) + " " + tracker_args + domainArg(domain),
                dir / "tracker.log");
  Child replay(std::string(CORT_REPLAY_BIN) + " " + (dir / "scene" / "detections.txt").string() +
                   " -c synthetic -q --max-speed --wait-timeout 30" + domainArg(domain),
               dir / "replay.log");
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  auto last_arrival = std::chrono::steady_clock::now();
  while (run.received.size() + reader.lost() < seq.frames.size() && std::chrono::steady_clock::now() < deadline) {
    auto m = reader.take(100ms);
    if (!m) {
      if (!run.received.empty() && std::chrono::steady_clock::now() - last_arrival > 5s) break;  // nothing more comes
      continue;
    }
    last_arrival = std::chrono::steady_clock::now();
    run.received.push_back(m->frame());
    std::this_thread::sleep_for(500us);
  }
  run.replay_exit = replay.wait(60s);
  run.tracker_exit = tracker.wait(60s);
  run.tracker_log = tracker.log();
  run.lost = reader.lost();
  run.dropped = reader.dropped();
  return run;
}

// cort-tracker --lossless with a subscriber slower than the tracker: cort/tracks waits for it,
// the tracker waits, cort-replay --max-speed waits, and every frame arrives, in order.
TEST(Pipeline, LosslessTracksWaitForASlowSubscriber) {
  const SlowSubscriberRun run = runSlowSubscriber(120, "pipeline-lossless", "--lossless");
  EXPECT_EQ(run.replay_exit, 0);
  EXPECT_EQ(run.tracker_exit, 0) << run.tracker_log;
  ASSERT_EQ(run.received.size(), run.published) << run.tracker_log;
  for (std::size_t i = 0; i < run.received.size(); ++i) ASSERT_EQ(run.received[i], static_cast<std::int64_t>(i));
  EXPECT_EQ(run.dropped, 0u);
  EXPECT_EQ(run.lost, 0u);
  EXPECT_NE(run.tracker_log.find("dropped 0"), std::string::npos) << run.tracker_log;
}

// The real-time default: the tracker never waits for a subscriber, so a slow one loses frames,
// but never silently: every frame is either received or counted lost, and what arrives is in order.
TEST(Pipeline, ASlowSubscriberWithoutLosslessCountsWhatItLoses) {
  const SlowSubscriberRun run = runSlowSubscriber(126, "pipeline-lossy", "");
  EXPECT_EQ(run.replay_exit, 0);
  EXPECT_EQ(run.tracker_exit, 0) << run.tracker_log;
  EXPECT_TRUE(std::is_sorted(run.received.begin(), run.received.end()));
  EXPECT_EQ(std::adjacent_find(run.received.begin(), run.received.end()), run.received.end());  // no repeats
  EXPECT_EQ(run.received.size() + run.lost, run.published) << "received " << run.received.size() << ", lost " << run.lost;
  std::cout << "slow subscriber: received " << run.received.size() << ", counted lost " << run.lost << "\n";
}

// Real data, many streams: the ten KITTI dev sequences (PointRCNN detections) replayed at full
// speed, one DDS stream each, tracked by cort-tracker (--lossless) and recorded, give cort-track's
// files byte for byte. cort-track runs online only here: the offline refinement of the kitti
// preset needs whole sequences and does not apply to the service. Skips without the data.
TEST(Pipeline, KittiDevSplitOverDdsEqualsCortTrack) {
  constexpr int kDomain = 127;
  const char* data = std::getenv("CORT_SHARED_DATA");
  const fs::path detections = fs::path(data ? data : "") / "kitti" / "detections" / "pointrcnn";
  if (data == nullptr || !fs::is_directory(detections / "Car"))
    GTEST_SKIP() << "KITTI PointRCNN detections not found (CORT_SHARED_DATA=" << (data ? data : "unset")
                 << "); this test needs ../shared/data";
  const fs::path dir = cort::testing::scratchDir("pipeline-kitti");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + detections.string() + " -c kitti -q -o " +
                                (dir / "track").string() +
                                " --set offline.backfill_tentative=false --set offline.max_interpolation_gap=0"
                                " --set offline.min_track_hits=0");
  ASSERT_EQ(track.exit_code, 0) << track.output;
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "live").string() + " -c kitti --expect-frames 4100" +
                   domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c kitti --lossless --wait-subscribers 1 --frames 4100" +
                    domainArg(kDomain),
                dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + detections.string() +
                                 " -c kitti -q --max-speed --wait-timeout 30" + domainArg(kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("published 4100 frames"), std::string::npos) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_NE(tracker.log().find("streams 10\n"), std::string::npos) << tracker.log();
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "track")) {
    const fs::path live = dir / "live" / entry.path().filename();
    ASSERT_TRUE(fs::exists(live)) << live << "\n" << record.log();
    EXPECT_EQ(readFile(live), readFile(entry.path())) << entry.path().filename();
    ++files;
  }
  EXPECT_EQ(files, 10);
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
