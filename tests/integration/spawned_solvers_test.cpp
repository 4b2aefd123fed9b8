// cort-tracker --spawn-solvers: the tracker starts one cort-solver per remote group itself. The
// tracks are cort-track's; a solver that dies is restarted and gets its group back, with no frame
// lost; and neither a stopped nor a killed tracker leaves a process or a shared-memory file
// behind (its solvers get SIGTERM from the kernel, and clean up after a killed tracker).
//
// Leftovers are this test's own: the shared-memory ports of its domain (numbered by domain,
// RTPS's rule) and the segments its processes had mapped (read from /proc/PID/maps while they
// ran). Other tests' files, in other domains, are not looked at.
//
// Domains 40, 41, 43 and 44; StaleSharedMemory works in a scratch directory.

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/dds/stale_shared_memory.hpp"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = cort::testing::ChildProcess;

std::string spawningTracker(const std::string& options, const std::string& frames, int domain, const fs::path& stats) {
  return std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups all" +
         " --spawn-solvers --solver-program " + CORT_SOLVER_BIN + " " + options +
         " --wait-solvers 20 --wait-subscribers 1 --wait-timeout 20 --frames " + frames + domainArg(domain) +
         statsArg(stats);
}

std::string recorder(const fs::path& out, const std::string& frames, int domain) {
  return std::string(CORT_RECORD_BIN) + " -q --echo -o " + out.string() + " --expect-frames " + frames + domainArg(domain);
}

std::string replayer(const std::string& scene, const std::string& pace, int domain) {
  return std::string(CORT_REPLAY_BIN) + " " + scene + " -q " + pace + " --wait-timeout 30" + domainArg(domain);
}

// The pids of the solvers the tracker's log says it started or restarted, in order.
std::vector<pid_t> spawnedPids(const std::string& log) {
  std::vector<pid_t> pids;
  static const std::regex line("(started|restarted) cort-solver for group \\w+ \\(pid (\\d+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it)
    pids.push_back(static_cast<pid_t>(std::stol((*it)[2])));
  return pids;
}

bool alive(pid_t pid) {
  // A zombie has exited: only its exit status is left for its parent.
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const auto close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z';
}

// The Fast DDS segments a process has mapped (its own and its peers').
void addMappedSegments(pid_t pid, std::set<std::string>& segments) {
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  static const std::regex segment("/dev/shm/(fastrtps_[0-9a-f]{16})$");
  for (std::string line; std::getline(maps, line);) {
    std::smatch m;
    if (std::regex_search(line, m, segment)) segments.insert(m[1]);
  }
}

// The Fast DDS segments and ports a process owns: those whose lock file it holds open.
void addOwnFiles(pid_t pid, std::set<std::string>& files) {
  std::error_code ec;
  static const std::regex lock("/dev/shm/(fastrtps_(port\\d+|[0-9a-f]{16}))_el$");
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = fs::read_symlink(fd.path(), ec).string();
    std::smatch m;
    if (!ec && std::regex_search(target, m, lock)) files.insert(m[1]);
  }
}

// What is left in /dev/shm of `files` (segments and ports, with their lock files and semaphores).
std::vector<std::string> leftoversOf(const std::set<std::string>& files) {
  std::vector<std::string> left;
  for (const std::string& f : files)
    for (const std::string& name : {f, f + "_el", "sem." + f + "_mutex"})
      if (fs::exists(fs::path("/dev/shm") / name)) left.push_back(name);
  return left;
}

// What is left in /dev/shm of the domain's ports and of `segments`.
std::vector<std::string> leftovers(int domain, const std::set<std::string>& segments) {
  std::vector<std::string> left;
  const int first = 7400 + 250 * domain;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    int port = 0;
    if ((std::sscanf(name.c_str(), "fastrtps_port%d", &port) == 1 || std::sscanf(name.c_str(), "sem.fastrtps_port%d", &port) == 1) &&
        port >= first && port < first + 250)
      left.push_back(name);
    for (const std::string& s : segments)
      if (name == s || name == s + "_el") left.push_back(name);
  }
  return left;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

// Waits until none of `pids` runs; true when they all stopped within `timeout`. Orphans come to
// this process (a child subreaper), which reaps them.
bool allStopped(const std::vector<pid_t>& pids, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    while (waitpid(-1, nullptr, WNOHANG) > 0) {
    }
    bool any = false;
    for (pid_t p : pids) any = any || alive(p);
    if (!any) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(20ms);
  }
}

// cort-record, a spawning cort-tracker (with `options`) and cort-replay of the scene in `dir` at
// `pace`, on `domain`, started in that order.
struct SpawnedPipeline {
  SpawnedPipeline(const fs::path& dir, const std::string& frames, int domain, const std::string& options)
      : dir(dir),
        domain(domain),
        record(recorder(dir / "out", frames, domain), dir / "record.log"),
        tracker(spawningTracker(options, frames, domain, dir / "tracker.json"), dir / "tracker.log") {}

  // Starts the replay once the tracker has started its solvers, and returns once the recorder has
  // echoed frame `until`; `solvers` are then the solvers' pids.
  ::testing::AssertionResult start(const std::string& pace, int until) {
    if (!waitForLog(tracker, "started cort-solver for group Cyclist"))
      return ::testing::AssertionFailure() << "no solvers started\n" << tracker.log();
    replay = std::make_unique<Child>(replayer(sceneArgs(dir / "scene"), pace, domain), dir / "replay.log");
    if (!waitForLog(record, "scene " + std::to_string(until) + " "))
      return ::testing::AssertionFailure() << "frame " << until << " not recorded\n" << record.log() << tracker.log();
    solvers = spawnedPids(tracker.log());
    if (solvers.size() != 3) return ::testing::AssertionFailure() << "not 3 solvers\n" << tracker.log();
    return ::testing::AssertionSuccess();
  }

  fs::path dir;
  int domain;
  Child record, tracker;
  std::unique_ptr<Child> replay;
  std::vector<pid_t> solvers;
};

class SpawnedSolvers : public ::testing::Test {
 protected:
  void SetUp() override { prctl(PR_SET_CHILD_SUBREAPER, 1); }
};

TEST(SpawnedSolversCli, BadOptionsAreErrorsNamingTheOption) {
  const auto no_groups = runCommand(std::string(CORT_TRACKER_BIN) + " -c synthetic --spawn-solvers" + domainArg(40));
  EXPECT_EQ(no_groups.exit_code, 2) << no_groups.output;
  EXPECT_NE(no_groups.output.find("--spawn-solvers needs --remote-groups"), std::string::npos) << no_groups.output;
  const auto cores_alone = runCommand(std::string(CORT_TRACKER_BIN) + " -c synthetic --solver-cores 0" + domainArg(40));
  EXPECT_EQ(cores_alone.exit_code, 2) << cores_alone.output;
  EXPECT_NE(cores_alone.output.find("--spawn-solvers"), std::string::npos) << cores_alone.output;
  const auto no_core = runCommand(std::string(CORT_TRACKER_BIN) +
                                  " -c synthetic --remote-groups all --spawn-solvers --solver-cores 4095 --wait-solvers 0" +
                                  " --solver-program " + CORT_SOLVER_BIN + domainArg(40));
  EXPECT_EQ(no_core.exit_code, 1) << no_core.output;
  EXPECT_NE(no_core.output.find("--solver-cores: core 4095 is not one cort-tracker may run on"), std::string::npos)
      << no_core.output;
  const auto not_a_core = runCommand(std::string(CORT_TRACKER_BIN) +
                                     " -c synthetic --remote-groups all --spawn-solvers --solver-cores 1x --wait-solvers 0" +
                                     domainArg(40));
  EXPECT_NE(not_a_core.exit_code, 0) << not_a_core.output;
  EXPECT_NE(not_a_core.output.find("'1x' is not a core number"), std::string::npos) << not_a_core.output;
  const auto no_program = runCommand(std::string(CORT_TRACKER_BIN) +
                                     " -c synthetic --remote-groups all --spawn-solvers --solver-program /nonexistent/cort-solver" +
                                     " --wait-solvers 0" + domainArg(40));
  EXPECT_EQ(no_program.exit_code, 1) << no_program.output;
  EXPECT_NE(no_program.output.find("--solver-program /nonexistent/cort-solver: not found"), std::string::npos)
      << no_program.output;
  // Secured, the solvers need their own role's profile, not the tracker's.
  const fs::path sec = scratchDir("spawned-solvers-security");
  const auto made = runCommand(std::string(CORT_SOURCE_DIR) + "/deploy/security/make-security.sh " + sec.string());
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const auto secured = runCommand(std::string(CORT_TRACKER_BIN) + " -c synthetic --remote-groups all --spawn-solvers" +
                                  " --wait-solvers 0 --security " + (sec / "tracker").string() + domainArg(40));
  EXPECT_EQ(secured.exit_code, 2) << secured.output;
  EXPECT_NE(secured.output.find("--spawn-solvers with DDS Security needs --solver-security DIR"), std::string::npos)
      << secured.output;
}

// Every group on a spawned solver, pinned: cort-track's file byte for byte, no failover; the
// tracker stops them at exit, and nothing of the test's domain is left in /dev/shm.
TEST_F(SpawnedSolvers, GiveCortTracksTracksAndStopWithTheTracker) {
  constexpr int kDomain = 40;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("spawned-solvers");
  const auto seq = makeScene(dir / "scene", 150, 17);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());
  std::set<std::string> segments;
  std::vector<pid_t> solvers;
  {
    SpawnedPipeline p(dir, frames, kDomain, "--solver-cores 0 --lossless");
    ASSERT_TRUE(p.start("--rate 100", 20));
    solvers = p.solvers;
    for (pid_t pid : solvers) addMappedSegments(pid, segments);
    addMappedSegments(p.tracker.pid(), segments);
    ASSERT_EQ(p.replay->wait(60s), 0) << p.replay->log();
    EXPECT_EQ(p.tracker.wait(60s), 0) << p.tracker.log();
    EXPECT_EQ(p.record.wait(60s), 0) << p.record.log();
    const std::string log = p.tracker.log();
    EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << log;
    EXPECT_NE(log.find("core 0)"), std::string::npos) << log;
    const auto stats = readStats(dir / "tracker.json");
    EXPECT_EQ(count(stats, "remote_frames"), 3 * seq.frames.size()) << log;
    EXPECT_EQ(count(stats, "failovers"), 0u) << log;
    EXPECT_EQ(count(stats, "solver_restarts"), 0u) << log;
  }
  EXPECT_GE(segments.size(), 4u) << "the tracker's and its solvers' own segments, at least";
  EXPECT_TRUE(allStopped(solvers, 10s)) << "a spawned solver outlived its tracker";
  EXPECT_EQ(join(leftovers(kDomain, segments)), "");
}

// The Car solver killed mid-run: the tracker restarts it, fails the group over meanwhile and
// hands it back to the new process; every frame has its tracks, and the killed solver's
// shared-memory files are removed by the tracker.
TEST_F(SpawnedSolvers, ADeadSolverIsRestartedAndGetsItsGroupBack) {
  constexpr int kDomain = 41;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("spawned-solvers-restart");
  const auto seq = makeScene(dir / "scene", 400, 29);
  const std::string scene = sceneArgs(dir / "scene");
  const std::string frames = std::to_string(seq.frames.size());
  std::set<std::string> segments;
  // 400 frames at 50 Hz: 8 s. The kill at frame 60; the restart comes 0.5 s later, the new
  // solver matches well within the 3 s solver timeout, so before the failure is noticed (it must
  // still get the group back), and the hand-back comes about 1.5 s after it matched.
  SpawnedPipeline p(dir, frames, kDomain, "--solver-timeout-ms 3000");
  ASSERT_TRUE(p.start("--rate 50", 60));
  const std::vector<pid_t> first = p.solvers;
  addOwnFiles(first[0], segments);
  ASSERT_EQ(::kill(first[0], SIGKILL), 0);
  ASSERT_EQ(p.replay->wait(60s), 0) << p.replay->log();
  EXPECT_EQ(p.tracker.wait(60s), 0) << p.tracker.log();
  EXPECT_EQ(p.record.wait(60s), 0) << p.record.log();
  const std::string log = p.tracker.log();
  EXPECT_NE(log.find("cort-solver for group Car (pid " + std::to_string(first[0]) + ") was killed"), std::string::npos)
      << log;
  EXPECT_NE(log.find("restarted cort-solver for group Car"), std::string::npos) << log;
  EXPECT_NE(log.find("hand-back #1: group Car"), std::string::npos) << log;
  const auto stats = readStats(dir / "tracker.json");
  EXPECT_EQ(count(stats, "frames"), seq.frames.size()) << log;
  EXPECT_EQ(count(stats, "solver_restarts"), 1u) << log;
  EXPECT_GE(count(stats, "failovers"), 1u) << log;
  EXPECT_GE(count(stats, "handbacks"), 1u) << log;
  EXPECT_EQ(count(stats, "lost"), 0u) << log;
  // Every frame that cort-track gives tracks has them here too.
  std::set<std::string> expected, got;
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  for (const auto* file : {"track.txt", "out/scene.txt"}) {
    std::istringstream rows(readFile(dir / file));
    for (std::string row; std::getline(rows, row);)
      (std::string(file) == "track.txt" ? expected : got).insert(row.substr(0, row.find(' ')));
  }
  EXPECT_EQ(got, expected);
  // The killed solver's segment and ports went with it (the tracker removed them when it reaped it).
  EXPECT_GE(segments.size(), 2u) << "its segment and its port, at least";
  EXPECT_EQ(join(leftoversOf(segments)), "") << log;
  // (At least its own: the cleanup also takes what other killed processes left, e.g. another
  // test's running beside this one.)
  EXPECT_TRUE(std::regex_search(log, std::regex("cort-tracker: removed [1-9][0-9]* stale shared-memory segment"))) << log;
}

// The tracker stopped by SIGTERM, and killed by SIGKILL, mid-run: its solvers stop with it, and
// nothing of its domain is left in /dev/shm (after a SIGKILL, the solvers remove the tracker's
// files).
TEST_F(SpawnedSolvers, NeitherAStoppedNorAKilledTrackerLeavesAProcessOrAFile) {
  for (const int sig : {SIGTERM, SIGKILL}) {
    const int domain = sig == SIGTERM ? 43 : 44;
    SCOPED_TRACE(sig == SIGTERM ? "SIGTERM" : "SIGKILL");
    const ShmCleanup cleanup(domain);
    const fs::path dir = scratchDir(sig == SIGTERM ? "spawned-solvers-term" : "spawned-solvers-kill");
    const auto seq = makeScene(dir / "scene", 400, 31);
    const std::string scene = sceneArgs(dir / "scene");
    const std::string frames = std::to_string(seq.frames.size());
    std::set<std::string> owned;
    std::vector<pid_t> solvers;
    std::string log;
    {
      SpawnedPipeline p(dir, frames, domain, "");
      ASSERT_TRUE(p.start("--rate 50", 50));
      solvers = p.solvers;
      for (pid_t pid : solvers) addOwnFiles(pid, owned);
      addOwnFiles(p.tracker.pid(), owned);
      Child& tracker = p.tracker;
      if (sig == SIGTERM) {
        // The input first, as an operator stops a pipeline: Fast DDS keeps the tracker's port
        // while a process that writes to it runs, and forever if that process is then killed
        // (which ChildProcess does to a replay that does not stop within 3 s).
        p.replay->signal(SIGTERM);
        EXPECT_NE(p.replay->wait(10s), -1) << "cort-replay did not stop on SIGTERM\n" << p.replay->log();  // 130: stopped early
      }
      tracker.signal(sig);
      const int code = tracker.wait(30s);
      if (sig == SIGTERM) {
        EXPECT_EQ(code, 0) << tracker.log();
      }
      EXPECT_TRUE(allStopped(solvers, 15s)) << "a spawned solver outlived its tracker\n" << tracker.log();
      log = tracker.log();  // with the solvers' last lines
      p.replay->signal(SIGTERM);
      p.record.signal(SIGTERM);
    }
    ASSERT_EQ(solvers.size(), 3u) << log;
    // A segment and a port at least for each of the 4 (loopback.xml: discovery stays on UDP).
    EXPECT_GE(owned.size(), 8u);
    // The tracker's and its solvers' own files. (cort-replay and cort-record, stopped by the
    // test after the tracker, may be killed by it when they do not stop within 3 s, and Fast DDS
    // keeps a port that a killed process had open: their files are not the tracker's to remove;
    // ShmCleanup takes them.)
    EXPECT_EQ(join(leftoversOf(owned)), "") << log;
    if (sig == SIGKILL) {
      // The solvers' last words: what the killed tracker left was removed.
      EXPECT_NE(log.find("is gone; removed"), std::string::npos) << log;
    }
  }
}

// The cleanup itself, on files made here: an owner that is gone (its lock free) loses its files;
// a live one (this process holds its lock) and files that are not Fast DDS's keep theirs.
TEST(StaleSharedMemory, RemovesOnlyWhatNoLiveProcessHolds) {
  const fs::path dir = scratchDir("stale-shm");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto touch = [&](const std::string& name) { std::ofstream(dir / name).put('x'); };
  for (const char* name : {"fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el", "fastrtps_port7411",
                           "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex", "fastrtps_fedcba9876543210",
                           "fastrtps_fedcba9876543210_el", "fastrtps_port7413", "fastrtps_port7413_el",
                           "sem.fastrtps_port7413_mutex", "fastrtps_notasegment_el", "other_el", "fastrtps_port7415",
                           "sem.fastrtps_port7415_mutex", "fastrtps_port7900"})
    touch(name);
  // Live owners: locks held through descriptors of this process.
  const int live_segment = ::open((dir / "fastrtps_fedcba9876543210_el").c_str(), O_RDONLY);
  const int live_port = ::open((dir / "fastrtps_port7413_el").c_str(), O_RDONLY);
  ASSERT_GE(live_segment, 0);
  ASSERT_GE(live_port, 0);
  ASSERT_EQ(::flock(live_segment, LOCK_EX | LOCK_NB), 0);
  ASSERT_EQ(::flock(live_port, LOCK_EX | LOCK_NB), 0);
  const cort::dds::StaleSharedMemory removed = cort::dds::removeStaleSharedMemory(dir.string());
  EXPECT_EQ(removed.segments, 1u);
  EXPECT_EQ(removed.ports, 1u);
  std::set<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.insert(e.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el",
                                         "fastrtps_port7413", "fastrtps_port7413_el", "sem.fastrtps_port7413_mutex",
                                         "fastrtps_notasegment_el", "other_el", "fastrtps_port7415",
                                         "sem.fastrtps_port7415_mutex", "fastrtps_port7900"}));
  // With domain 0 (ports 7400-7649), also its ports that no one listens on (no lock file): 7415.
  const cort::dds::StaleSharedMemory unlistened = cort::dds::removeStaleSharedMemory(dir.string(), 0);
  EXPECT_EQ(unlistened.ports, 1u);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7415"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7415_mutex"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7413")) << "listened on (its lock file is there)";
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7900")) << "another domain's";
  ::close(live_segment);
  ::close(live_port);
  EXPECT_EQ(cort::dds::removeStaleSharedMemory((dir / "missing").string()).segments, 0u);  // no directory: nothing
}

}  // namespace
