// The pipeline (cort-replay -> cort-tracker -> cort-record) with class groups solved by cort-solver
// processes: the same tracks as cort-track, a solver killed mid-run (failover to a local solver,
// no frame lost), and a solver that comes back (hand-back). Figures are read from each process's
// --stats JSON; failovers and hand-backs are also checked as the log messages they are.
//
// Start-up order comes from the processes' own waits (--wait-solvers, --wait-subscribers, and
// cort-replay waiting for the tracker); "mid-run" is a frame number the recorder has echoed.
//
// Each test has its own DDS domain (116, 117, 119).

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/io/formats.hpp"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = cort::testing::ChildProcess;

// Every frame has rows up to the end of the scene, and no id twice in a frame. Returns the
// number of frames with rows.
std::size_t checkRows(const fs::path& recorded, std::int64_t last_frame, const std::string& log) {
  EXPECT_TRUE(fs::exists(recorded)) << recorded;
  std::int64_t last = -1;
  std::map<std::int64_t, std::set<std::int64_t>> ids;
  for (const auto& row : cort::io::readKittiTracks(recorded.string())) {
    last = std::max<std::int64_t>(last, row.frame);
    EXPECT_TRUE(ids[row.frame].insert(row.id).second) << "id " << row.id << " twice in frame " << row.frame;
  }
  // Rows right up to the end: the last frames with detections have tracks.
  EXPECT_GE(last, last_frame - 5) << log;
  return ids.size();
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

  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain) + statsArg(dir / "car.json"),
            dir / "car.log");
  Child pedestrian(std::string(CORT_SOLVER_BIN) + " --group Pedestrian -c synthetic" + domainArg(kDomain),
                   dir / "pedestrian.log");
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --expect-frames " +
                   frames + domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car,Pedestrian"
                    " --solver-timeout-ms 5000 --wait-solvers 20 --wait-subscribers 1 --wait-timeout 30 --frames " +
                    frames + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --max-speed --wait-timeout 30" +
                                 domainArg(kDomain));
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

// SIGKILL the Car solver mid-run: the tracker fails over to a local solver and still outputs every
// frame, with valid rows and unique ids per frame.
TEST(Pipeline, KillingARemoteSolverLosesNoFrame) {
  constexpr int kDomain = 117;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("pipeline-failover");
  const auto seq = makeScene(dir / "scene", 300, 23);
  ASSERT_EQ(seq.frames.size(), 300u);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());

  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain), dir / "car.log");
  Child pedestrian(std::string(CORT_SOLVER_BIN) + " --group Pedestrian -c synthetic" + domainArg(kDomain),
                   dir / "pedestrian.log");
  Child record(std::string(CORT_RECORD_BIN) + " -q --echo -o " + (dir / "out").string() +
                   " --expect-frames " + frames + domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car,Pedestrian"
                    " --solver-timeout-ms 500 --wait-solvers 20 --wait-subscribers 1 --wait-timeout 30 --frames " +
                    frames + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  Child replay(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --rate 100 --wait-timeout 30" + domainArg(kDomain),
               dir / "replay.log");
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
  EXPECT_GT(checkRows(dir / "out" / "scene.txt", seq.frames.back().number, log), 200u);
  pedestrian.signal(SIGINT);
  EXPECT_EQ(pedestrian.wait(10s), 0) << pedestrian.log();
}

// Kill the Car solver, then start a new one: the tracker fails over to a local solver, hands the
// group back to the new solver once it is matched both ways, and still outputs every frame with
// unique ids in each frame (the group's tracks restart with new ids at each switch).
TEST(Pipeline, ASolverThatComesBackGetsItsGroupBack) {
  constexpr int kDomain = 119;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("pipeline-handback");
  const auto seq = makeScene(dir / "scene", 500, 29);
  ASSERT_EQ(seq.frames.size(), 500u);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());
  const std::string solver = std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain);

  auto car = std::make_unique<Child>(solver, dir / "car1.log");
  Child record(std::string(CORT_RECORD_BIN) + " -q --echo -o " + (dir / "out").string() +
                   " --expect-frames " + frames + domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car"
                    " --solver-timeout-ms 500 --wait-solvers 20 --wait-subscribers 1 --wait-timeout 20 --frames " +
                    frames + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  // 500 frames at 50 Hz: 10 s. Kill at frame 75 (about 1.5 s in), a new solver at frame 150
  // (about 3 s); the hand-back comes about 1.5 s (kHandBackDelay) after the new solver matched.
  Child replay(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --rate 50 --wait-timeout 30" + domainArg(kDomain),
               dir / "replay.log");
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
  EXPECT_GT(checkRows(dir / "out" / "scene.txt", seq.frames.back().number, log), 400u);
  // The new solver really solved frames after the hand-back.
  car2.signal(SIGINT);
  EXPECT_EQ(car2.wait(10s), 0) << car2.log();
  EXPECT_GT(count(readStats(dir / "car2.json"), "solved"), 0u) << car2.log();
}

}  // namespace
