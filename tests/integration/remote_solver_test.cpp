// The pipeline (cort-replay -> cort-tracker -> cort-record) with class groups solved by cort-solver
// processes: the same tracks as cort-track, a solver killed mid-run (failover to a local solver,
// no frame lost), and a solver that comes back (hand-back). Figures are read from each process's
// --stats JSON; failovers and hand-backs are also checked as the log messages they are.
//
// Start-up order comes from the processes' own waits (--wait-solvers, --wait-subscribers, and
// cort-replay waiting for the tracker); "mid-run" is a frame number the recorder has echoed.
//
// Each test has its own DDS domain (116, 117, 119; the pipelining tests 82 to 85).

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <numeric>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/group_state.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/io/formats.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = cort::testing::ChildProcess;


// The pipeline's processes on `domain`, written once; each test adds what it is about.
std::string solverCommand(const std::string& group, int domain) {
  return std::string(CORT_SOLVER_BIN) + " --group " + group + " -c synthetic" + domainArg(domain);
}

// cort-record writing OUT/scene.txt; --echo prints "stream frame ntracks total_us" per frame, which
// the mid-run tests wait for.
std::string recordCommand(const fs::path& out, const std::string& frames, int domain, bool echo) {
  return std::string(CORT_RECORD_BIN) + (echo ? " -q --echo" : " -q") + " -o " + out.string() + " --expect-frames " +
         frames + domainArg(domain);
}

// cort-tracker with embeddings and `groups` remote, waiting for its solvers and its recorder;
// `options` are the test's own (timeouts, depth, --lossless).
std::string trackerCommand(const std::string& groups, const std::string& options, const std::string& frames, int domain,
                           const fs::path& stats) {
  return std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups " + groups +
         " " + options + " --wait-solvers 20 --wait-subscribers 1 --frames " + frames + domainArg(domain) +
         statsArg(stats);
}

// cort-replay of `scene` at `pace` (--max-speed, --rate N), waiting for the tracker.
std::string replayCommand(const std::string& scene, const std::string& pace, int domain) {
  return std::string(CORT_REPLAY_BIN) + " " + scene + " -q " + pace + " --wait-timeout 30" + domainArg(domain);
}

// The Car and Pedestrian groups solved by cort-solver processes (Cyclist stays local): the
// result is still cort-track's file byte for byte.
TEST(Pipeline, RemoteSolversGiveTheSameTracks) {
  constexpr int kDomain = 116;
  const auto help = runCommand(std::string(CORT_SOLVER_BIN) + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"--group", "--config", "--set", "--domain", "--quiet", "--stats"})
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  EXPECT_EQ(runCommand(std::string(CORT_SOLVER_BIN)).exit_code, 2);  // --group is required
  const auto unknown = runCommand(std::string(CORT_SOLVER_BIN) + " --group Truck -c synthetic" + domainArg(kDomain));
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("Car, Pedestrian, Cyclist"), std::string::npos) << unknown.output;
  const fs::path dir = scratchDir("pipeline-remote");
  const auto seq = makeScene(dir / "scene", 150, 17);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());

  Child car(solverCommand("Car", kDomain) + statsArg(dir / "car.json"), dir / "car.log");
  Child pedestrian(solverCommand("Pedestrian", kDomain), dir / "pedestrian.log");
  Child record(recordCommand(dir / "out", frames, kDomain, false), dir / "record.log");
  Child tracker(trackerCommand("Car,Pedestrian", "--solver-timeout-ms 5000 --wait-timeout 30", frames, kDomain,
                               dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay = runCommand(replayCommand(scene, "--max-speed", kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << tracker.log();
  EXPECT_NE(tracker.log().find("remote groups Car,Pedestrian"), std::string::npos) << tracker.log();
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "failovers"), 0u) << tracker.log();
  // Both remote groups answered every frame (frames without a group's detections are sent too).
  EXPECT_EQ(count(tracked, "remote_frames"), 2 * seq.frames.size()) << tracker.log();
  car.signal(SIGINT);
  pedestrian.signal(SIGINT);
  EXPECT_EQ(car.wait(10s), 0) << car.log();
  EXPECT_EQ(pedestrian.wait(10s), 0) << pedestrian.log();
  const auto solved = readStats(dir / "car.json");
  EXPECT_EQ(solved["tool"], "cort-solver");
  EXPECT_EQ(solved["group"], "Car");
  EXPECT_EQ(count(solved, "solved"), seq.frames.size()) << car.log();
  EXPECT_EQ(count(solved, "invalid"), 0u);
}

// SIGKILL the Car solver mid-run, without state recovery: the tracker fails over to a local
// solver that starts empty and still outputs every frame, with valid rows and unique ids per
// frame (the Car tracks get new ids, so the file is not cort-track's).
TEST(Pipeline, KillingARemoteSolverLosesNoFrame) {
  constexpr int kDomain = 117;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("pipeline-failover");
  const auto seq = makeScene(dir / "scene", 300, 23);
  ASSERT_EQ(seq.frames.size(), 300u);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());

  Child car(solverCommand("Car", kDomain), dir / "car.log");
  Child pedestrian(solverCommand("Pedestrian", kDomain), dir / "pedestrian.log");
  Child record(recordCommand(dir / "out", frames, kDomain, true), dir / "record.log");
  Child tracker(trackerCommand("Car,Pedestrian", "--solver-timeout-ms 500 --wait-timeout 30 --no-state-recovery",
                               frames, kDomain, dir / "tracker.json"),
                dir / "tracker.log");
  Child replay(replayCommand(scene, "--rate 100", kDomain), dir / "replay.log");
  // Mid-run: once the recorder has frame 100 of 300 (--echo: "stream frame ntracks total_us").
  ASSERT_TRUE(waitForLog(record, "scene 100 ")) << record.log() << tracker.log();
  car.signal(SIGKILL);
  ASSERT_EQ(replay.wait(60s), 0) << replay.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log() << tracker.log();

  const std::string log = tracker.log();
  EXPECT_NE(log.find("failover #1: group Car"), std::string::npos) << log;
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), seq.frames.size()) << log;
  EXPECT_GE(count(tracked, "failovers"), 1u) << log;
  EXPECT_EQ(count(tracked, "state_recoveries"), 0u) << log;
  EXPECT_NE(log.find("(the group's tracks restart empty)"), std::string::npos) << log;
  EXPECT_GT(checkRows(dir / "out" / "scene.txt", seq.frames.back().number, log), 200u);
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  EXPECT_NE(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << "the Car tracks restarted with new ids";
  pedestrian.signal(SIGINT);
  EXPECT_EQ(pedestrian.wait(10s), 0) << pedestrian.log();
}

// Kill the Car solver, then start a new one: the tracker fails over to a local solver that goes
// on from the solver's last published state (cort/group/Car/state) plus the frames since, hands
// the group back with its tracks to the new solver once it is matched both ways, and the file is
// cort-track's byte for byte: no frame lost, no id changed by either switch.
TEST(Pipeline, ASolverThatComesBackGetsItsGroupBack) {
  constexpr int kDomain = 119;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("pipeline-handback");
  const auto seq = makeScene(dir / "scene", 500, 29);
  ASSERT_EQ(seq.frames.size(), 500u);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());
  const std::string solver = solverCommand("Car", kDomain);

  auto car = std::make_unique<Child>(solver, dir / "car1.log");
  Child record(recordCommand(dir / "out", frames, kDomain, true), dir / "record.log");
  Child tracker(trackerCommand("Car", "--solver-timeout-ms 500 --wait-timeout 20", frames, kDomain, dir / "tracker.json"),
                dir / "tracker.log");
  // 500 frames at 50 Hz: 10 s. Kill at frame 75 (about 1.5 s in), a new solver at frame 150
  // (about 3 s); the hand-back comes about 1.5 s (kHandBackDelay) after the new solver matched.
  Child replay(replayCommand(scene, "--rate 50", kDomain), dir / "replay.log");
  ASSERT_TRUE(waitForLog(record, "scene 75 ")) << record.log() << tracker.log();
  car->signal(SIGKILL);
  ASSERT_TRUE(waitForLog(record, "scene 150 ")) << record.log() << tracker.log();
  Child car2(solver + statsArg(dir / "car2.json"), dir / "car2.log");
  ASSERT_EQ(replay.wait(60s), 0) << replay.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log() << tracker.log();
  car.reset();

  const std::string log = tracker.log();
  EXPECT_NE(log.find("failover #1: group Car"), std::string::npos) << log;
  EXPECT_NE(log.find("hand-back #1: group Car"), std::string::npos) << log;
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), seq.frames.size()) << log;
  EXPECT_GE(count(tracked, "handbacks"), 1u) << log;
  EXPECT_EQ(count(tracked, "state_recoveries"), count(tracked, "failovers")) << log;
  EXPECT_EQ(count(tracked, "state_losses"), 0u) << log;
  EXPECT_EQ(count(tracked, "refused_states"), 0u) << log;
  EXPECT_NE(log.find("goes on with its tracks"), std::string::npos) << log;
  EXPECT_GT(checkRows(dir / "out" / "scene.txt", seq.frames.back().number, log), 400u);
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << log;
  // The new solver really solved frames after the hand-back.
  car2.signal(SIGINT);
  EXPECT_EQ(car2.wait(10s), 0) << car2.log();
  const auto solved = readStats(dir / "car2.json");
  EXPECT_GT(count(solved, "solved"), 0u) << car2.log();
  EXPECT_EQ(count(solved, "resumed"), 1u) << car2.log();
  EXPECT_GT(count(solved, "states_published"), 0u) << car2.log();
}

// --- pipelining (cort-tracker --pipeline-depth) ------------------------------------------------

// Every class group on its own cort-solver, at full speed with back-pressure (cort-replay
// --max-speed, cort-tracker --lossless), one frame in flight and up to 64: cort-track's file byte
// for byte, every frame recorded, no failover, no answer refused.
TEST(Pipeline, PipelinedRemoteSolversGiveTheSameTracks) {
  const fs::path dir = scratchDir("pipeline-remote-depth");
  const auto seq = makeScene(dir / "scene", 400, 31);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());
  for (const auto& [domain, depth] : {std::pair{82, 1}, std::pair{83, 64}}) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    const ShmCleanup cleanup(domain);
    const fs::path run = dir / ("depth-" + std::to_string(depth));
    fs::create_directories(run);
    std::vector<std::unique_ptr<Child>> solvers;
    for (const char* group : {"Car", "Pedestrian", "Cyclist"})
      solvers.push_back(std::make_unique<Child>(solverCommand(group, domain), run / (std::string(group) + ".log")));
    Child record(recordCommand(run / "out", frames, domain, false) + statsArg(run / "record.json"), run / "record.log");
    Child tracker(trackerCommand("all",
                                 "--lossless --solver-timeout-ms 5000 --wait-timeout 30 --pipeline-depth " +
                                     std::to_string(depth),
                                 frames, domain, run / "tracker.json"),
                  run / "tracker.log");
    const auto replay = runCommand(replayCommand(scene, "--max-speed", domain));
    ASSERT_EQ(replay.exit_code, 0) << replay.output;
    EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
    EXPECT_EQ(record.wait(60s), 0) << record.log();
    EXPECT_EQ(readFile(run / "out" / "scene.txt"), readFile(dir / "track.txt")) << tracker.log();
    EXPECT_NE(tracker.log().find("pipeline depth " + std::to_string(depth)), std::string::npos) << tracker.log();
    const auto tracked = readStats(run / "tracker.json");
    EXPECT_EQ(count(tracked, "frames"), seq.frames.size()) << tracker.log();
    EXPECT_EQ(count(tracked, "failovers"), 0u) << tracker.log();
    EXPECT_EQ(count(tracked, "refused_answers"), 0u) << tracker.log();
    // The replay outruns the tracker; the tracker then leaves detections queued while a stream's
    // join is full, instead of tracking frames without their embeddings.
    for (const char* iou_only : {"iou_only_overflow", "iou_only_late", "iou_only_skipped"})
      EXPECT_EQ(count(tracked, iou_only), 0u) << iou_only << "\n" << tracker.log();
    EXPECT_GE(count(tracked, "pipeline_peak"), 1u) << tracker.log();
    EXPECT_LE(count(tracked, "pipeline_peak"), static_cast<std::uint64_t>(depth)) << "the depth bounds it";
    const auto recorded = readStats(run / "record.json");
    EXPECT_EQ(count(recorded, "frames"), seq.frames.size()) << record.log();
    EXPECT_EQ(count(recorded, "missing_frames"), 0u) << record.log();
    for (auto& s : solvers) {
      s->signal(SIGINT);
      EXPECT_EQ(s->wait(10s), 0) << s->log();
    }
  }
}

// SIGKILL the Car solver mid-run at full speed with up to 32 frames in flight: the frame whose
// answer does not come and the frames in flight after it are solved locally, in order, so every
// frame is tracked and recorded, with unique ids per frame. At full speed the replay outpaces
// the tracker, so the tracker mostly has frames waiting and frames in flight when the solver
// dies: the failover line and failover_in_flight say how many.
TEST(Pipeline, KillingARemoteSolverWithFramesInFlightLosesNoFrame) {
  constexpr int kDomain = 84;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("pipeline-failover-in-flight");
  const auto seq = makeScene(dir / "scene", 4000, 37);
  ASSERT_EQ(seq.frames.size(), 4000u);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());

  Child car(solverCommand("Car", kDomain), dir / "car.log");
  Child pedestrian(solverCommand("Pedestrian", kDomain), dir / "pedestrian.log");
  Child record(recordCommand(dir / "out", frames, kDomain, true) + statsArg(dir / "record.json"), dir / "record.log");
  Child tracker(trackerCommand("Car,Pedestrian", "--lossless --pipeline-depth 32 --solver-timeout-ms 500 --wait-timeout 30",
                               frames, kDomain, dir / "tracker.json"),
                dir / "tracker.log");
  Child replay(replayCommand(scene, "--max-speed", kDomain), dir / "replay.log");
  ASSERT_TRUE(waitForLog(record, "scene 300 ")) << record.log() << tracker.log();
  car.signal(SIGKILL);
  ASSERT_EQ(replay.wait(120s), 0) << replay.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log() << tracker.log();

  const std::string log = tracker.log();
  EXPECT_NE(log.find("failover #1: group Car"), std::string::npos) << log;
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), seq.frames.size()) << log;
  // Car's, once. A Pedestrian solver starved of CPU past its liveliness lease on a loaded machine
  // is failed over too (a CI run saw it): that is the service working, not this test's subject.
  const std::regex car_failover("failover #[0-9]+: group Car,");
  EXPECT_EQ(std::distance(std::sregex_iterator(log.begin(), log.end(), car_failover), std::sregex_iterator()), 1) << log;
  EXPECT_GE(count(tracked, "failovers"), 1u) << log;
  // How many frames were in flight behind the failed one depends on timing (a clean CI run saw 0):
  // at most the depth less the failed frame, and when there were any the log says so.
  // TrackerPipeline.ARemoteThatFailsWithFramesInFlightLosesNoFrame fails over with frames in flight
  // deterministically.
  EXPECT_LE(count(tracked, "failover_in_flight"), 31u) << log;
  if (count(tracked, "failover_in_flight") > 0) {
    EXPECT_NE(log.find("later frames in flight are solved here too, in order"), std::string::npos) << log;
  }
  const auto recorded = readStats(dir / "record.json");
  EXPECT_EQ(count(recorded, "frames"), seq.frames.size()) << record.log();
  EXPECT_EQ(count(recorded, "missing_frames"), 0u) << record.log();
  EXPECT_GT(checkRows(dir / "out" / "scene.txt", seq.frames.back().number, log), 3800u);
  pedestrian.signal(SIGINT);
  EXPECT_EQ(pedestrian.wait(10s), 0) << pedestrian.log();
}

// A peer on cort/group/Car/tracks answering frames the tracker never sent (frame numbers far
// ahead, another run, a stream it never asked about) before the real solver answers, then the
// run at full speed with frames in flight: every such answer is refused and counted
// (refused_answers), none is held, and the tracks are still cort-track's byte for byte. So are
// batches: one answering frames not in flight (each of its answers refused), and batches that
// are invalid as a whole even though they name the very frames the tracker sends first (more
// than kMaxBatchFrames answers; two answers out of order), whose every answer is refused. And
// states on cort/group/Car/state that the tracker may not use (malformed, another group or
// configuration, a stream or run it never sent) are each refused and counted (refused_states).
TEST(Pipeline, AnswersForNoFrameInFlightAreRefusedAndCounted) {
  constexpr int kDomain = 85;
  constexpr int kEach = 60;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("pipeline-hostile-answers");
  const auto seq = makeScene(dir / "scene", 200, 41);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());

  Child car(solverCommand("Car", kDomain), dir / "car.log");
  Child record(recordCommand(dir / "out", frames, kDomain, false), dir / "record.log");
  Child tracker(trackerCommand("Car", "--lossless --pipeline-depth 16 --solver-timeout-ms 5000 --wait-timeout 30", frames,
                               kDomain, dir / "tracker.json"),
                dir / "tracker.log");
  cort::dds::Participant participant("remote_solver_test", kDomain);
  cort::dds::Writer<cort::msg::GroupTracks, cort::msg::GroupTracksPubSubType> answers(
      participant, cort::dds::topic::groupTracks("Car"), cort::dds::groupQos());
  ASSERT_TRUE(answers.waitForReaders(1, 30s)) << tracker.log();
  const auto answer = [&](const std::string& stream, std::uint32_t run, const std::vector<std::int64_t>& frames) {
    cort::msg::GroupTracks m;
    m.stream(stream);
    m.group("Car");
    m.run(run);
    for (std::int64_t f : frames) m.frames().emplace_back().frame(f);
    ASSERT_TRUE(answers.write(m));
  };
  for (int k = 0; k < kEach; ++k) {
    answer("scene", 0, {1000000 + k});  // far ahead: never in flight
    answer("scene", 7, {k});            // another run
    answer("intruder", 0, {k});         // a stream the tracker never asked about
  }
  const std::int64_t first = seq.frames.front().number;
  std::vector<std::int64_t> oversized(cort::dds::kMaxBatchFrames + 1);
  std::iota(oversized.begin(), oversized.end(), first);
  answer("scene", 0, oversized);                          // more answers than a batch may hold
  answer("scene", 0, {first + 1, first});                 // out of order within the batch
  answer("scene", 0, {2000000, 2000001, 2000002});        // a batch for frames not in flight
  const std::uint64_t batch_answers = oversized.size() + 2 + 3;
  // In the tracker's reader before the first real answer: the first wait for one takes them all.
  ASSERT_TRUE(answers.waitForAcknowledgments(30s));
  // States (cort/group/Car/state) no tracker may use, each its own stream (KEEP_LAST 1 per
  // stream): malformed, of another group or configuration, of a stream or run never sent.
  cort::dds::Writer<cort::msg::GroupState, cort::msg::GroupStatePubSubType> states(
      participant, cort::dds::topic::groupState("Car"), cort::dds::groupStateQos());
  ASSERT_TRUE(states.waitForReaders(1, 30s)) << tracker.log();
  cort::TrackerConfig cars;
  cars.classes = {"Car"};
  cort::ClassSolver one({"Car", {0}}, cars);
  cort::Frame born;
  born.detections.push_back({0, 0.9f, cort::Box{10, 10, 60, 40}});
  one.step(born, {0});
  const std::vector<std::function<void(cort::msg::GroupState&)>> spoiled = {
      [](cort::msg::GroupState& m) { m.tracks()[0].kalman_covariance()[0] = std::nan(""); },
      [](cort::msg::GroupState& m) { m.tracks()[0].lifecycle(cort::msg::TRACK_DELETED); },
      [](cort::msg::GroupState& m) { m.tracks()[0].embedding_capacity(100000); },
      [](cort::msg::GroupState& m) { m.tracks()[0].embedding_dimension(4); m.tracks()[0].embeddings({1.0f}); },
      [](cort::msg::GroupState& m) { m.group("Pedestrian"); },
      [](cort::msg::GroupState& m) { m.config_fingerprint(1); },
      [](cort::msg::GroupState&) {},                             // a stream never sent
      [](cort::msg::GroupState& m) { m.stream("scene"); m.run(5); },  // another run
  };
  for (std::size_t k = 0; k < spoiled.size(); ++k) {
    cort::msg::GroupState m =
        cort::dds::toGroupStateMessage(one.snapshot(), "spoiled" + std::to_string(k), 0, "Car", 0);
    spoiled[k](m);
    ASSERT_TRUE(states.write(m));
  }
  ASSERT_TRUE(states.waitForAcknowledgments(30s));
  Child replay(replayCommand(scene, "--max-speed", kDomain), dir / "replay.log");
  ASSERT_EQ(replay.wait(60s), 0) << replay.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << tracker.log();
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), seq.frames.size()) << tracker.log();
  EXPECT_EQ(count(tracked, "failovers"), 0u) << tracker.log();
  EXPECT_EQ(count(tracked, "refused_answers"), 3u * kEach + batch_answers) << tracker.log();
  EXPECT_EQ(count(tracked, "refused_states"), spoiled.size()) << tracker.log();
  car.signal(SIGINT);
  EXPECT_EQ(car.wait(10s), 0) << car.log();
}

}  // namespace
