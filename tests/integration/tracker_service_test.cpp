// cort-tracker end to end: the service runs as a child process, this test publishes the frames
// of a synthetic scene on cort/detections (+ cort/embeddings) and subscribes cort/tracks. Every
// frame must come back exactly once, in order, and equal a local cort::Tracker run with the same
// configuration on the same frames (boxes travel as doubles, so "equal" is exact).
//
// Each test has its own DDS domain (121, 122, 123, 140, 141, 213, 225): tests sharing a domain and a topic
// see each other's samples.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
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
#include "cort/dds/tracker_configuration.hpp"
#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/run_command.hpp"
#include "integration/tracker_session.hpp"

namespace {

using namespace std::chrono_literals;
using DetectionsWriter = cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
using EmbeddingsWriter = cort::dds::Writer<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType>;
using TracksReader = cort::dds::Reader<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType>;

using cort::testing::ChildProcess;

// The shared synthetic configuration and scene (tracker_session.hpp).
cort::config::CortConfig syntheticConfig() { return cort::testing::syntheticTrackerConfig(); }
cort::synth::Scene makeScene(int frames, std::uint32_t seed) { return cort::testing::syntheticScene(frames, seed); }

// One frame to publish, and whether the service must accept it.
struct Outgoing {
  cort::msg::DetectionFrame detections;
  std::optional<cort::msg::EmbeddingFrame> embeddings;
  bool valid = true;  // false: the service must skip it
};

std::vector<Outgoing> toOutgoing(const cort::synth::Scene& scene, const std::string& stream, bool embeddings) {
  std::vector<Outgoing> out;
  for (const cort::Frame& f : scene.detections.frames) {
    Outgoing o;
    o.detections = cort::dds::toDetectionsMessage(f, {stream, 0, 1242, 375});
    if (embeddings) o.embeddings = cort::dds::toEmbeddingsMessage(f, stream, "synthetic");
    out.push_back(std::move(o));
  }
  return out;
}

struct Received {
  cort::msg::TrackFrame tracks;
  std::int64_t received_ns = 0;  // system clock, when take() returned it
};

struct ServiceRun {
  std::vector<Received> received;
  int exit_code = -1;
  std::string log;
  nlohmann::json stats;  // the service's --stats JSON
};

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Starts cort-tracker with `args` in `domain`, publishes `frames` (stamp_ns = publish time) every
// `period`, and collects `expected` Tracks messages.
ServiceRun runService(const std::string& name, int domain, std::vector<std::string> args,
                      const std::vector<Outgoing>& frames, std::size_t expected,
                      std::chrono::microseconds period = 5000us) {
  const auto dir = cort::testing::scratchDir(name);
  const std::string log_path = (dir / "cort-tracker.log").string();
  // --wait-subscribers 1: the tracker subscribes to detections only once its tracks writer has
  // matched this process's reader, so seeing its detections reader means nothing is lost.
  args.insert(args.begin(), {CORT_TRACKER_BIN, "--domain", std::to_string(domain), "--idle-timeout", "30",
                             "--wait-subscribers", "1", "--wait-timeout", "30", "--stats", (dir / "stats.json").string()});
  ServiceRun run;
  {
    ChildProcess service(args, log_path);
    EXPECT_TRUE(service.started());
    {
      cort::dds::Participant participant(name, domain);
      TracksReader tracks(participant, cort::dds::topic::kTracks, cort::dds::tracksQos(), 4096);
      DetectionsWriter detections(participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
      const bool with_embeddings = !frames.empty() && frames.front().embeddings.has_value();
      std::optional<EmbeddingsWriter> embeddings;
      if (with_embeddings) embeddings.emplace(participant, cort::dds::topic::kEmbeddings, cort::dds::embeddingsQos());

      const bool matched = detections.waitForReaders(1, 30s) && tracks.waitForWriters(1, 30s) &&
                           (!embeddings || embeddings->waitForReaders(1, 30s));
      EXPECT_TRUE(matched) << "cort-tracker never matched; its log:\n" << cort::testing::readFile(log_path);
      if (matched) {
        std::atomic<bool> stop{false};
        std::thread receiver([&] {
          const auto end = std::chrono::steady_clock::now() + 60s;
          while (run.received.size() < expected && !stop && std::chrono::steady_clock::now() < end) {
            if (auto m = tracks.take(50ms)) run.received.push_back({std::move(*m), nowNs()});
          }
        });
        auto next = std::chrono::steady_clock::now();
        for (const Outgoing& o : frames) {
          std::this_thread::sleep_until(next);
          next += period;
          cort::msg::DetectionFrame d = o.detections;
          d.stamp_ns(nowNs());
          EXPECT_TRUE(detections.write(d));
          if (o.embeddings && embeddings) {
            EXPECT_TRUE(embeddings->write(*o.embeddings));
          }
        }
        EXPECT_TRUE(detections.waitForAcknowledgments(10s));
        if (embeddings) {
          EXPECT_TRUE(embeddings->waitForAcknowledgments(10s));
        }
        run.exit_code = service.wait(30s);
        // The service has exited (and waited for our acknowledgments): nothing more will come.
        stop = true;
        receiver.join();
        // Anything beyond `expected` (there must be none).
        while (auto m = tracks.take(100ms)) run.received.push_back({std::move(*m), nowNs()});
      }
    }
  }
  run.log = cort::testing::readFile(log_path);
  run.stats = nlohmann::json::parse(cort::testing::readFile(dir / "stats.json"), nullptr, false);
  if (!run.stats.is_object()) run.stats = nlohmann::json::object();  // the checks then fail on the values
  return run;
}

// The service's answer for one frame equals the local tracker's exactly (boxes are doubles).
void expectSameTracks(const cort::FrameResult& local, const cort::msg::TrackFrame& got) {
  ASSERT_EQ(got.frame(), local.frame);
  cort::testing::expectSameTracks(local, got);
}

// Tracks `frames` (valid ones only) locally and compares with the service's messages for `stream`.
void expectMatchesLocalRun(const std::vector<Outgoing>& frames, const std::vector<const Received*>& got,
                           const std::string& stream) {
  const cort::config::CortConfig config = syntheticConfig();
  cort::Tracker tracker(config.tracker);
  std::size_t g = 0;
  for (const Outgoing& o : frames) {
    if (!o.valid) continue;
    ASSERT_LT(g, got.size()) << stream << ": frame " << o.detections.frame() << " never arrived";
    const cort::msg::TrackFrame& message = got[g++]->tracks;
    ASSERT_EQ(message.stream(), stream);
    ASSERT_EQ(message.frame(), o.detections.frame()) << stream << ": frames out of order, missing or repeated";
    // A frame the service tracked IoU-only (its embeddings were late) is tracked IoU-only here too.
    const cort::msg::EmbeddingFrame* embeddings = o.embeddings && !message.iou_only() ? &*o.embeddings : nullptr;
    cort::Frame frame = cort::dds::toFrame(o.detections, embeddings);
    expectSameTracks(tracker.step(frame), message);
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_EQ(g, got.size()) << stream << ": more messages than tracked frames";
}

std::vector<const Received*> ofStream(const ServiceRun& run, const std::string& stream) {
  std::vector<const Received*> out;
  for (const Received& r : run.received)
    if (r.tracks.stream() == stream) out.push_back(&r);
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

// End-to-end latency: stamp_ns (set when the detections were published) to when this process
// took the Tracks message. Informational; printed and recorded as test properties.
void reportLatency(const ServiceRun& run, const std::string& what) {
  std::vector<double> latency_us;
  for (const Received& r : run.received)
    latency_us.push_back(static_cast<double>(r.received_ns - r.tracks.stamp_ns()) / 1000.0);
  if (latency_us.empty()) return;
  double sum = 0.0;
  for (double l : latency_us) sum += l;
  const double mean = sum / static_cast<double>(latency_us.size());
  const double p99 = percentile(latency_us, 99.0);
  std::cout << "end-to-end latency (detections publish -> tracks received), " << what << ", "
            << latency_us.size() << " frames: mean " << mean << " us, p99 " << p99 << " us, max "
            << *std::max_element(latency_us.begin(), latency_us.end()) << " us\n";
  ::testing::Test::RecordProperty("latency_mean_us", std::to_string(mean));
  ::testing::Test::RecordProperty("latency_p99_us", std::to_string(p99));
}

TEST(TrackerService, TracksEqualLocalRunWithEmbeddings) {
  constexpr int kFrames = 200;
  const auto frames = toOutgoing(makeScene(kFrames, 7), "cam0", true);
  // A generous join wait: the embeddings follow their detections within microseconds, but ctest
  // runs tests in parallel on 2 cores.
  const ServiceRun run = runService("tracker_service_embeddings", 121,
                                    {"-c", "synthetic", "--embeddings", "--join-wait-ms", "1000", "--frames",
                                     std::to_string(kFrames)},
                                    frames, kFrames);
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.received.size(), static_cast<std::size_t>(kFrames)) << run.log;
  expectMatchesLocalRun(frames, ofStream(run, "cam0"), "cam0");
  std::size_t iou_only = 0;
  for (const Received& r : run.received) {
    iou_only += r.tracks.iou_only() ? 1 : 0;
    EXPECT_GT(r.tracks.timings().total_us(), 0.0f);
  }
  EXPECT_EQ(iou_only, 0u) << "embeddings were late although the join wait is 1 s";
  EXPECT_EQ(run.stats.value("frames", 0), kFrames) << run.log;
  EXPECT_EQ(run.stats.value("invalid_frames", -1), 0) << run.log;
  EXPECT_EQ(run.stats.value("iou_only_late", -1), 0) << run.log;
  reportLatency(run, "200 Hz, with embeddings");
}

TEST(TrackerService, StreamsAreTrackedIndependently) {
  constexpr int kFrames = 100;
  const auto cam0 = toOutgoing(makeScene(kFrames, 3), "cam0", false);
  const auto cam1 = toOutgoing(makeScene(kFrames, 4), "cam1", false);
  std::vector<Outgoing> interleaved;
  for (int f = 0; f < kFrames; ++f) {
    interleaved.push_back(cam0[static_cast<std::size_t>(f)]);
    interleaved.push_back(cam1[static_cast<std::size_t>(f)]);
  }
  const ServiceRun run = runService("tracker_service_streams", 122,
                                    {"-c", "synthetic", "--frames", std::to_string(2 * kFrames), "--quiet"},
                                    interleaved, 2 * kFrames, 2500us);
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.received.size(), static_cast<std::size_t>(2 * kFrames)) << run.log;
  for (const Received& r : run.received) EXPECT_FALSE(r.tracks.iou_only()) << "no embeddings were expected";
  {
    SCOPED_TRACE("cam0");
    expectMatchesLocalRun(cam0, ofStream(run, "cam0"), "cam0");
  }
  {
    SCOPED_TRACE("cam1");
    expectMatchesLocalRun(cam1, ofStream(run, "cam1"), "cam1");
  }
  reportLatency(run, "2 streams interleaved at 400 Hz, IoU-only");
}

TEST(TrackerService, MalformedFramesAreSkippedAndCounted) {
  constexpr int kFrames = 40;
  auto frames = toOutgoing(makeScene(kFrames, 5), "cam0", false);
  // A NaN box (rejected by cort::dds::validate) and an unknown class id (rejected by
  // Tracker::step), each in the first frame with detections from 10 and from 25 on.
  std::vector<int> bad;
  for (int from : {10, 25}) {
    int f = from;
    while (frames[static_cast<std::size_t>(f)].detections.detections().empty()) ++f;
    bad.push_back(f);
  }
  auto& nan_frame = frames[static_cast<std::size_t>(bad[0])];
  nan_frame.detections.detections()[0].box().x1(std::numeric_limits<double>::quiet_NaN());
  nan_frame.valid = false;
  auto& class_frame = frames[static_cast<std::size_t>(bad[1])];
  class_frame.detections.detections()[0].class_id(99);
  class_frame.valid = false;
  const std::size_t expected = kFrames - 2;
  const ServiceRun run = runService("tracker_service_malformed", 123,
                                    {"-c", "synthetic", "--frames", std::to_string(expected)}, frames, expected);
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.received.size(), expected) << run.log;
  EXPECT_EQ(run.stats.value("invalid_frames", 0), 2) << run.log;
  EXPECT_NE(run.log.find("cort/detections frame " + std::to_string(bad[0]) + ": detections[0].box.x1 is NaN"),
            std::string::npos)
      << run.log;
  EXPECT_NE(run.log.find("frame " + std::to_string(bad[1]) + ", detection 0: class id 99"), std::string::npos)
      << run.log;
  // The frames after each bad one are tracked, and exactly as a local run that never saw them.
  expectMatchesLocalRun(frames, ofStream(run, "cam0"), "cam0");
}

// Frames over the configuration's limits and boxes beyond the core's rule: each refused before
// anything is tracked (the detections frame by cort::dds::validate, the crowded one by
// Tracker::step), logged with its stream and frame, counted, and the tracker goes on exactly as a
// local run that never saw them. Before, a finite 1e200 box failed after the filters had been
// predicted, and a frame too large for memory ended the process with std::bad_alloc.
TEST(TrackerService, FramesOverTheLimitsAndHugeBoxesAreRefusedAndCounted) {
  constexpr int kFrames = 40;
  constexpr int kMaxDetections = 20;
  auto frames = toOutgoing(makeScene(kFrames, 7), "cam0", false);
  std::vector<int> bad;
  for (int from : {12, 28}) {
    int f = from;
    while (frames[static_cast<std::size_t>(f)].detections.detections().empty()) ++f;
    bad.push_back(f);
  }
  auto& crowded = frames[static_cast<std::size_t>(bad[0])];
  auto& dets = crowded.detections.detections();
  const cort::msg::Detection first = dets[0];
  while (dets.size() < kMaxDetections + 1) dets.push_back(first);
  crowded.valid = false;
  auto& huge = frames[static_cast<std::size_t>(bad[1])];
  huge.detections.detections()[0].box().x2(1e200);
  huge.valid = false;
  const std::size_t expected = kFrames - 2;
  const ServiceRun run = runService(
      "tracker_service_limits", 225,
      {"-c", "synthetic", "--set", "limits.max_detections=" + std::to_string(kMaxDetections), "--frames",
       std::to_string(expected)},
      frames, expected);
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.received.size(), expected) << run.log;
  EXPECT_EQ(run.stats.value("invalid_frames", 0), 2) << run.log;
  EXPECT_NE(run.log.find("cort/detections stream 'cam0': frame " + std::to_string(bad[0]) + ": " +
                         std::to_string(kMaxDetections + 1) + " detections, more than limits.max_detections (" +
                         std::to_string(kMaxDetections) + ")"),
            std::string::npos)
      << run.log;
  EXPECT_NE(run.log.find("cort/detections frame " + std::to_string(bad[1]) +
                         ": detections[0].box.x2 is 1e+200, outside [-1e+09, 1e+09] (stream 'cam0')"),
            std::string::npos)
      << run.log;
  expectMatchesLocalRun(frames, ofStream(run, "cam0"), "cam0");
}

// A publisher whose frame numbers jump (frames 10..14 and 40..79 never sent): the service
// predicts across the gaps exactly as the core does offline (where a file reader pads the missing
// frames with empty ones, which gives the same tracks: frame_gap_test), so its tracks equal a local
// Tracker's on the same frames. The 40-frame gap is longer than out_patience (30): every track
// from before it ends in it, none goes on.
TEST(TrackerService, FrameGapsArePredictedAcross) {
  auto all = toOutgoing(makeScene(150, 11), "cam0", false);
  std::vector<Outgoing> frames;
  for (Outgoing& o : all) {
    const std::int64_t n = o.detections.frame();
    if ((n >= 10 && n < 15) || (n >= 40 && n < 80)) continue;
    frames.push_back(std::move(o));
  }
  const ServiceRun run = runService("tracker_service_gaps", 140,
                                    {"-c", "synthetic", "--frames", std::to_string(frames.size())}, frames,
                                    frames.size());
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.received.size(), frames.size()) << run.log;
  expectMatchesLocalRun(frames, ofStream(run, "cam0"), "cam0");
  std::set<std::uint64_t> before_gap, after_gap;
  for (const Received& r : run.received) {
    for (const cort::msg::Track& t : r.tracks.tracks()) {
      if (t.state() == cort::msg::TrackState::TRACK_DELETED) continue;
      (r.tracks.frame() < 40 ? before_gap : after_gap).insert(t.id());
    }
  }
  EXPECT_FALSE(before_gap.empty());
  for (std::uint64_t id : after_gap) EXPECT_EQ(before_gap.count(id), 0u) << "track " << id << " outlived the gap";
}

// Three streams on remote Car and Pedestrian solvers: the streams are tracked in parallel, so
// several streams' requests for a group can be outstanding at once, and each answer must reach
// its stream. Every stream still equals its local run, with no failover.
TEST(TrackerService, RemoteSolversServeStreamsTrackedInParallel) {
  constexpr int kDomain = 141;
  constexpr int kFrames = 80;
  const auto dir = cort::testing::scratchDir("tracker_service_remote_streams");
  const std::vector<std::string> streams = {"cam0", "cam1", "cam2"};
  std::vector<std::vector<Outgoing>> per_stream;
  for (std::size_t s = 0; s < streams.size(); ++s)
    per_stream.push_back(toOutgoing(makeScene(kFrames, 30 + static_cast<std::uint32_t>(s)), streams[s], false));
  std::vector<Outgoing> interleaved;
  for (int f = 0; f < kFrames; ++f)
    for (auto& frames : per_stream) interleaved.push_back(frames[static_cast<std::size_t>(f)]);
  const std::string domain = std::to_string(kDomain);
  ChildProcess car({CORT_SOLVER_BIN, "--group", "Car", "-c", "synthetic", "--domain", domain}, (dir / "car.log").string());
  ChildProcess pedestrian({CORT_SOLVER_BIN, "--group", "Pedestrian", "-c", "synthetic", "--domain", domain},
                          (dir / "pedestrian.log").string());
  const ServiceRun run = runService("tracker_service_remote_streams_tracker", kDomain,
                                    {"-c", "synthetic", "--threads", "3", "--remote-groups", "Car,Pedestrian",
                                     "--solver-timeout-ms", "5000", "--wait-solvers", "20", "--frames",
                                     std::to_string(interleaved.size())},
                                    interleaved, interleaved.size(), 1000us);
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.received.size(), interleaved.size()) << run.log;
  for (std::size_t s = 0; s < streams.size(); ++s) {
    SCOPED_TRACE(streams[s]);
    expectMatchesLocalRun(per_stream[s], ofStream(run, streams[s]), streams[s]);
  }
  EXPECT_EQ(run.stats.value("failovers", -1), 0) << run.log;
  EXPECT_GT(run.stats.value("remote_frames", 0), 0) << run.log;  // the solvers answered
}

// A peer announcing solvers that do not exist on cort/solver_status: 100 for groups this
// tracker does not have with its own configuration (refused: counted as invalid_statuses, the
// 1st, 2nd, 4th... logged) and 100 with another configuration (each logged once, not used).
// What the tracker keeps grows with its own groups only; the real solver of group Car serves
// it as if the peer were not there.
TEST(TrackerService, InventedSolverAnnouncementsAreRefusedAndCounted) {
  constexpr int kDomain = 213;
  constexpr int kFrames = 40, kInvented = 100;
  const auto dir = cort::testing::scratchDir("tracker_service_invented_solvers");
  const std::vector<Outgoing> frames = toOutgoing(makeScene(kFrames, 47), "cam0", false);
  const auto config = syntheticConfig();
  const std::uint64_t fingerprint = cort::dds::pipelineFingerprint(config.tracker, config.mode);
  cort::dds::Participant peer("tracker_service_invented_solvers_peer", kDomain);
  cort::dds::Writer<cort::msg::SolverStatus, cort::msg::SolverStatusPubSubType> status(
      peer, cort::dds::topic::kSolverStatus, cort::dds::solverStatusQos());
  for (int i = 0; i < 2 * kInvented; ++i) {
    cort::msg::SolverStatus s;
    s.solver_id("invented:" + std::to_string(i));
    s.group("invented" + std::to_string(i));
    s.host("nowhere");
    s.config_fingerprint(i < kInvented ? fingerprint : fingerprint ^ 1);
    s.active(true);
    ASSERT_TRUE(status.write(s));  // TRANSIENT_LOCAL: the tracker gets them when it starts
  }
  // The real solver starts once the tracker has every invented announcement (the last one is
  // logged): until then the tracker waits for it (--wait-solvers), so the run cannot end before
  // the peer's TRANSIENT_LOCAL history reached it.
  const std::string tracker_name = "tracker_service_invented_solvers_tracker";
  const auto tracker_log = std::filesystem::temp_directory_path() /
                           ("cort-test-" + tracker_name + "-" + std::to_string(::getpid())) / "cort-tracker.log";
  std::optional<ChildProcess> car;
  std::thread starter([&] {
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (std::chrono::steady_clock::now() < deadline &&
           cort::testing::readFile(tracker_log).find("cort-solver invented:199 ") == std::string::npos)
      std::this_thread::sleep_for(20ms);
    car.emplace(std::vector<std::string>{CORT_SOLVER_BIN, "--group", "Car", "-c", "synthetic", "--domain",
                                         std::to_string(kDomain)},
                (dir / "car.log").string());
  });
  const ServiceRun run = runService(tracker_name, kDomain,
                                    {"-c", "synthetic", "--remote-groups", "Car", "--solver-timeout-ms", "5000",
                                     "--wait-solvers", "20", "--frames", std::to_string(frames.size())},
                                    frames, frames.size(), 1000us);
  starter.join();
  ASSERT_EQ(run.exit_code, 0) << run.log;
  ASSERT_EQ(run.received.size(), frames.size()) << run.log;
  expectMatchesLocalRun(frames, ofStream(run, "cam0"), "cam0");
  EXPECT_EQ(run.stats.value("failovers", -1), 0) << run.log;
  EXPECT_GT(run.stats.value("remote_frames", 0), 0) << run.log;  // the solver answered
  EXPECT_EQ(run.stats.value("invalid_statuses", -1), kInvented) << run.log;
  std::size_t refused_lines = 0, other_lines = 0;
  for (std::size_t at = run.log.find("is none of this tracker's groups"); at != std::string::npos;
       at = run.log.find("is none of this tracker's groups", at + 1))
    ++refused_lines;
  for (std::size_t at = run.log.find(") runs configuration "); at != std::string::npos;
       at = run.log.find(") runs configuration ", at + 1))
    ++other_lines;
  EXPECT_EQ(refused_lines, 7u) << run.log;  // 1, 2, 4, ..., 64
  EXPECT_EQ(other_lines, static_cast<std::size_t>(kInvented)) << run.log;
}

}  // namespace
