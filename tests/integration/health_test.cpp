// cort/health and cort-status against a real pipeline: cort-replay -> cort-tracker (the Car group
// on a remote cort-solver) -> cort-record. Every process appears with its figures (the tracker's
// frames are what it tracked, the solver's what it solved, the recorder's what it wrote, the
// replay's what it published), a killed process shows as gone, processes that stop cleanly as
// stopped. A live cort-status --json (one JSON object per refresh and line) watches from the
// start; cort-status --once --json is asked while the pipeline stands. The camera side too:
// cort-detector --publish-images -> cort-reid -> cort-tracker --embeddings.
//
// No wall-clock threshold: every wait is for a condition, bounded only so that a broken build
// fails instead of hanging. Domains 50 to 53.

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;
using Child = cort::testing::ChildProcess;

namespace {

// The row of `program` in a cort-status JSON object (null when absent).
nlohmann::json rowOf(const nlohmann::json& status, const std::string& program) {
  if (!status.is_object() || !status.contains("processes")) return nullptr;
  for (const auto& row : status["processes"])
    if (row.value("program", "") == program) return row;
  return nullptr;
}

// The first line of `child`'s output (JSON objects, one a line) for which `accept` holds, waited
// for at most `timeout`; null when none came.
nlohmann::json waitForStatus(Child& child, const std::function<bool(const nlohmann::json&)>& accept,
                             std::chrono::milliseconds timeout = 60s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::istringstream lines(child.log());
    for (std::string line; std::getline(lines, line);) {
      const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
      if (j.is_object() && accept(j)) return j;
    }
    if (!child.running()) break;
    std::this_thread::sleep_for(100ms);
  }
  return nullptr;
}

bool hasState(const nlohmann::json& row, const char* state) { return row.is_object() && row.value("state", "") == state; }

std::string statusCommand(int domain) { return std::string(CORT_STATUS_BIN) + domainArg(domain); }

}  // namespace

TEST(Health, EveryProcessOfAPipelineShowsItsFiguresAndAKilledOneIsGone) {
  constexpr int kDomain = 50;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("health-pipeline");
  const auto seq = makeScene(dir / "scene", 120, 41);
  const std::uint64_t frames = seq.frames.size();
  const std::string scene = sceneArgs(dir / "scene");

  Child live(statusCommand(kDomain) + " --json --period 0.2", dir / "live.log");
  // The solver is killed below: on UDP only (the loopback profile without shared memory), so it
  // leaves nothing in /dev/shm for another test's stale-segment count to find.
  std::string profile = readFile(CORT_DDS_TEST_PROFILE);
  const std::string shm_use = "<transport_id>cort_shm</transport_id>\n        <transport_id>cort_udp_loopback";
  ASSERT_NE(profile.find(shm_use), std::string::npos) << "deploy/dds/loopback.xml changed: " << profile;
  profile.replace(profile.find(shm_use), shm_use.size(), "<transport_id>cort_udp_loopback");
  writeFile(dir / "udp-loopback.xml", profile);
  Child solver("/usr/bin/env FASTRTPS_DEFAULT_PROFILES_FILE=" + (dir / "udp-loopback.xml").string() + " " +
                   CORT_SOLVER_BIN + " --group Car -c synthetic -q --health-period 0.2" + domainArg(kDomain),
               dir / "solver.log");
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --health-period 0.2" +
                   domainArg(kDomain) + statsArg(dir / "record.json"),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) +
                    " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car --solver-timeout-ms 5000 "
                    "--wait-solvers 20 --wait-subscribers 1 --wait-timeout 30 -q --health-period 0.2" +
                    domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  // At 100 frames/s the replay lives about 1.2 s, several health periods: at --max-speed it could
  // stop before the live cort-status had discovered it (seen once in CI under load).
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --rate 100 --wait-timeout 30" +
                                 " --health-period 0.2" + domainArg(kDomain) + statsArg(dir / "replay.json"));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(count(readStats(dir / "replay.json"), "frames"), frames);

  // The live table saw the replay publish every frame and stop cleanly.
  const auto replayed = waitForStatus(live, [&](const nlohmann::json& j) {
    return hasState(rowOf(j, "cort-replay"), "stopped");
  });
  ASSERT_TRUE(replayed.is_object()) << live.log();
  EXPECT_EQ(rowOf(replayed, "cort-replay")["frames"], frames) << replayed.dump();

  // cort-status --once while the rest stands, until the tracker, solver and recorder have all
  // the frames (they get there in that order, a sample period apart).
  nlohmann::json once;
  for (int attempt = 0; attempt < 30; ++attempt) {
    const auto r = runCommand(statusCommand(kDomain) + " --once --json --wait 1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    once = nlohmann::json::parse(r.output, nullptr, false);
    ASSERT_TRUE(once.is_object()) << r.output;
    const auto t = rowOf(once, "cort-tracker"), s = rowOf(once, "cort-solver"), w = rowOf(once, "cort-record");
    if (t.is_object() && s.is_object() && w.is_object() && t["frames"] == frames && s["frames"] == frames &&
        w["frames"] == frames)
      break;
  }
  for (const char* program : {"cort-tracker", "cort-solver", "cort-record"}) {
    const auto row = rowOf(once, program);
    ASSERT_TRUE(row.is_object()) << program << " missing: " << once.dump();
    EXPECT_EQ(row["state"], "running") << once.dump();
    EXPECT_EQ(row["frames"], frames) << program << ": " << once.dump();
    EXPECT_EQ(row["dropped"], 0) << program;
    EXPECT_EQ(row["lost"], 0) << program;
    EXPECT_EQ(row["invalid"], 0) << program;
    EXPECT_NE(row["process"].get<std::string>().find(std::string(":") + program), std::string::npos);
    EXPECT_GE(row["age_s"].get<double>(), 0.0);
    EXPECT_GE(row["uptime_s"].get<double>(), 0.0);
  }
  EXPECT_EQ(once["refused"], 0) << once.dump();
  // While it tracked, some sample of the tracker had per-frame times behind its percentiles.
  const auto timed = waitForStatus(live, [&](const nlohmann::json& j) {
    const auto t = rowOf(j, "cort-tracker");
    return t.is_object() && t["latency_frames"].get<std::uint64_t>() > 0;
  });
  ASSERT_TRUE(timed.is_object()) << live.log();
  const auto t = rowOf(timed, "cort-tracker");
  EXPECT_GT(t["latency_p50_us"].get<double>(), 0.0) << t.dump();
  EXPECT_LE(t["latency_p50_us"].get<double>(), t["latency_p99_us"].get<double>()) << t.dump();

  // A killed solver is gone (its liveliness lapses); the tracker goes on.
  solver.signal(SIGKILL);
  EXPECT_NE(solver.wait(10s), 0);
  const auto killed = waitForStatus(live, [&](const nlohmann::json& j) { return hasState(rowOf(j, "cort-solver"), "gone"); });
  ASSERT_TRUE(killed.is_object()) << live.log();
  EXPECT_EQ(rowOf(killed, "cort-tracker")["state"], "running") << killed.dump();

  // The tracker and recorder stop cleanly: stopped, with their final figures, which are their
  // summaries'.
  tracker.signal(SIGINT);
  EXPECT_EQ(tracker.wait(30s), 0) << tracker.log();
  record.signal(SIGINT);
  EXPECT_EQ(record.wait(30s), 0) << record.log();
  const auto stopped = waitForStatus(live, [&](const nlohmann::json& j) {
    return hasState(rowOf(j, "cort-tracker"), "stopped") && hasState(rowOf(j, "cort-record"), "stopped");
  });
  ASSERT_TRUE(stopped.is_object()) << live.log();
  EXPECT_EQ(rowOf(stopped, "cort-tracker")["frames"], count(readStats(dir / "tracker.json"), "frames"));
  EXPECT_EQ(rowOf(stopped, "cort-record")["frames"], count(readStats(dir / "record.json"), "frames"));
  EXPECT_EQ(count(readStats(dir / "tracker.json"), "frames"), frames);
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.log();
}

// --health-period 0 publishes nothing; cort-status --once with nobody there prints an empty table.
TEST(Health, APeriodOfZeroPublishesNothing) {
  constexpr int kDomain = 51;
  const fs::path dir = scratchDir("health-off");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --health-period 0" + domainArg(kDomain),
                dir / "tracker.log");
  // Up and running (its participant exists) before the question, or an empty answer proves nothing.
  ASSERT_TRUE(waitForLog(tracker, "cort-tracker: domain 51")) << tracker.log();
  const auto r = runCommand(statusCommand(kDomain) + " --once --json --wait 2.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output, nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.output;
  EXPECT_TRUE(j["processes"].empty()) << r.output;
  const auto text = runCommand(statusCommand(kDomain) + " --once --wait 0");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.output.find("PROGRAM"), std::string::npos) << text.output;
  for (const char* bad : {" --health-period -1", " --health-period nan", " --health-period 4000"})
    EXPECT_EQ(runCommand(std::string(CORT_TRACKER_BIN) + bad).exit_code, 2) << bad;
  const auto help = runCommand(statusCommand(kDomain) + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"--once", "--json", "--domain", "--security", "--max-processes", "gone"})
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  tracker.signal(SIGINT);
  EXPECT_EQ(tracker.wait(10s), 0) << tracker.log();
}

// The camera side: cort-detector publishes images and detections, cort-reid embeds them, the
// tracker tracks them; each stops cleanly with the frames it handled.
TEST(Health, TheCameraSideShowsItsFiguresToo) {
  constexpr int kDomain = 52;
  constexpr int kFrames = 30;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("health-camera");
  const auto clip = runCommand(std::string(CORT_SYNTH_BIN) + " --preset mix-2-2-2 --frames " + std::to_string(kFrames) +
                               " --width 480 --height 180 --render png --output " + (dir / "clip").string());
  ASSERT_EQ(clip.exit_code, 0) << clip.output;
  Child live(statusCommand(kDomain) + " --json --period 0.2", dir / "live.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 10000 --frames " +
                    std::to_string(kFrames) + " --health-period 0.2" + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  Child reid(std::string(CORT_REID_BIN) + " -q --frames " + std::to_string(kFrames) + " --health-period 0.2" +
                 domainArg(kDomain) + statsArg(dir / "reid.json"),
             dir / "reid.log");
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream clip --publish-images " +
                                   "--rate 20 --wait-subscribers 2 --wait-timeout 30 --health-period 0.2 " +
                                   (dir / "clip" / "img1").string() + domainArg(kDomain) +
                                   statsArg(dir / "detector.json"));
  ASSERT_EQ(detector.exit_code, 0) << detector.output;
  EXPECT_EQ(reid.wait(60s), 0) << reid.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  const auto stopped = waitForStatus(live, [&](const nlohmann::json& j) {
    return hasState(rowOf(j, "cort-detector"), "stopped") && hasState(rowOf(j, "cort-reid"), "stopped") &&
           hasState(rowOf(j, "cort-tracker"), "stopped");
  });
  ASSERT_TRUE(stopped.is_object()) << live.log();
  EXPECT_EQ(rowOf(stopped, "cort-detector")["frames"], count(readStats(dir / "detector.json"), "frames"));
  EXPECT_EQ(rowOf(stopped, "cort-reid")["frames"], count(readStats(dir / "reid.json"), "frames"));
  EXPECT_EQ(rowOf(stopped, "cort-tracker")["frames"], kFrames);
  for (const char* program : {"cort-detector", "cort-reid", "cort-tracker"}) {
    EXPECT_EQ(rowOf(stopped, program)["invalid"], 0) << program << ": " << stopped.dump();
    EXPECT_EQ(rowOf(stopped, program)["dropped"], 0) << program << ": " << stopped.dump();
  }
  EXPECT_EQ(count(readStats(dir / "detector.json"), "frames"), static_cast<std::uint64_t>(kFrames));
  live.signal(SIGINT);
  EXPECT_EQ(live.wait(10s), 0) << live.log();
}

// A hostile peer on cort/health: every bad field is refused and counted, nothing else shown,
// the good process beside it is; far more processes than --max-processes never grow the table.
TEST(Health, CortStatusRefusesWhatAHostilePeerPublishes) {
  constexpr int kDomain = 53;
  const fs::path dir = scratchDir("health-hostile");
  Child status(statusCommand(kDomain) + " --json --period 0.2 --max-processes 4", dir / "status.log");
  cort::dds::Participant participant("health-test", kDomain);
  using HealthWriter = cort::dds::Writer<cort::msg::Health, cort::msg::HealthPubSubType>;
  HealthWriter writer(participant, cort::dds::topic::kHealth, cort::dds::healthQos().withMaxStreams(64));
  ASSERT_TRUE(writer.waitForReaders(1, 30s));
  const auto good = [](int pid) {
    cort::msg::Health h;
    h.process("peer:" + std::to_string(pid) + ":cort-tracker");
    h.program("cort-tracker");
    h.host("peer");
    h.state(cort::msg::HEALTH_RUNNING);
    h.stamp_ns(1000);
    h.uptime_s(1.0);
    h.period_s(1.0);
    h.frames(5);
    return h;
  };
  const double nan = std::nan("");
  std::vector<cort::msg::Health> bad;
  for (int i = 0; i < 7; ++i) bad.push_back(good(100 + i));
  bad[0].latency_p50_us(static_cast<float>(nan));
  bad[1].uptime_s(-1.0);
  bad[2].state(static_cast<cort::msg::HealthState>(7));
  bad[3].program("cort tracker\n");
  bad[4].process("peer:104:cort-solver");  // not its program
  bad[5].period_s(std::numeric_limits<double>::infinity());
  bad[6].host(std::string("\x1b[2J", 4));
  for (const auto& h : bad) ASSERT_TRUE(writer.write(h));
  ASSERT_TRUE(writer.write(good(1)));
  const auto seen = waitForStatus(status, [&](const nlohmann::json& j) {
    return j["refused"].get<std::uint64_t>() >= bad.size() && rowOf(j, "cort-tracker").is_object();
  });
  ASSERT_TRUE(seen.is_object()) << status.log();
  EXPECT_EQ(seen["refused"], bad.size()) << seen.dump();
  ASSERT_EQ(seen["processes"].size(), 1u) << seen.dump();
  EXPECT_EQ(seen["processes"][0]["process"], "peer:1:cort-tracker");
  // 40 more live processes: 3 fit beside the first, the rest are refused.
  for (int pid = 2; pid < 42; ++pid) ASSERT_TRUE(writer.write(good(pid)));
  const auto full = waitForStatus(status, [&](const nlohmann::json& j) {
    return j["refused"].get<std::uint64_t>() >= bad.size() + 37;
  });
  ASSERT_TRUE(full.is_object()) << status.log();
  EXPECT_EQ(full["processes"].size(), 4u) << full.dump();
  EXPECT_EQ(full["refused"], bad.size() + 37) << full.dump();
  status.signal(SIGINT);
  EXPECT_EQ(status.wait(10s), 0) << status.log();
}
