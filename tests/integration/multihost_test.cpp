// The pipeline across hosts: three network namespaces made by tools/netns-hosts.sh (each with its
// own /dev/shm, joined by veth pairs through a bridge in a fourth namespace, and to nothing
// else), cort-tracker on "tracker", the cort-solver workers on "solver", cort-replay and
// cort-record on "io", all on deploy/dds/multihost-udp.xml (UDP only: nothing between hosts can
// go through shared memory). Each case runs the deployment twice:
//   - every class group remote, at full speed with back-pressure: cort-track's file byte for byte,
//     no failover, and no process opened anything in /dev/shm;
//   - the solver host taken down mid-run (its cable: the bridge port down, and every cort-solver
//     SIGKILLed), then brought back (port up, the solvers started again): every group fails over
//     to the tracker's local solver, no frame is lost (every frame tracked and recorded), and each
//     group is handed back to its new solver (the tracker's log and --stats, as
//     remote_solver_test checks them), and with state recovery (the solvers' states, the tracks
//     handed back) the file is cort-track's byte for byte: not one id changed.
// The cases: multicast discovery (Fast DDS's simple discovery), a discovery server (`fastdds
// discovery` on the bridge's namespace; every process its client through ROS_DISCOVERY_SERVER, no
// multicast), and DDS Security on (deploy/security/make-security.sh's profiles, every process
// with its role's).
//
// Needs root (CAP_NET_ADMIN): where namespaces cannot be made the cases skip, saying why. The
// namespaces are removed when the test ends, however it ends (tools/netns-hosts.sh: their holders
// die with the script, which stops with this process).
//
// Domains 20-25, this file's alone (the namespaces are private networks anyway).

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = ChildProcess;

const std::string kHostsScript = std::string(CORT_SOURCE_DIR) + "/tools/netns-hosts.sh";
const std::string kProfile = std::string(CORT_SOURCE_DIR) + "/deploy/dds/multihost-udp.xml";
const std::vector<std::string> kGroups = {"Car", "Pedestrian", "Cyclist"};
constexpr int kSkip = 77;  // tools/netns-hosts.sh hold: namespaces cannot be made here

// The hosts of one case, held by `tools/netns-hosts.sh hold` for as long as this object lives.
// Declare it before the processes that run in it: they are stopped first.
class Hosts {
 public:
  explicit Hosts(const fs::path& dir)
      : dir_(dir / "hosts"),
        holder_(kHostsScript + " hold " + dir_.string() + " tracker solver io", dir / "hosts.log") {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (!fs::exists(dir_ / "ready") && holder_.running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(10ms);
    if (fs::exists(dir_ / "ready")) return;
    exit_code_ = holder_.running() ? -1 : holder_.wait(0ms);
  }
  ~Hosts() {
    holder_.signal(SIGTERM);
    holder_.wait(10s);
  }
  Hosts(const Hosts&) = delete;
  Hosts& operator=(const Hosts&) = delete;

  bool ready() const { return exit_code_ == 0; }
  bool unavailable() const { return exit_code_ == kSkip; }
  std::string log() const { return holder_.log(); }

  // `command` run on `host` (its network namespace and /dev/shm): the process is the command's.
  std::string on(const std::string& host, const std::string& command) const {
    return kHostsScript + " exec " + dir_.string() + " " + host + " " + command;
  }
  // The host's cable: its bridge port up or down.
  void link(const std::string& host, bool up) const {
    const auto r = runCommand(kHostsScript + " link " + dir_.string() + " " + host + (up ? " up" : " down"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  // The output of `command` run on `host`.
  std::string output(const std::string& host, const std::string& command) const {
    const auto r = runCommand(on(host, command));
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.output;
    return r.output;
  }

 private:
  fs::path dir_;
  mutable Child holder_;
  int exit_code_ = 0;
};

// How the processes find and trust each other: multicast discovery or a discovery server, DDS
// Security or none.
struct Deployment {
  std::string discovery_server;  // ADDR:PORT, or empty for multicast discovery
  fs::path security;             // make-security.sh's OUTDIR, or empty

  // The environment and command of a CORT process of `role` (deploy/security/README.md's roles).
  std::string command(const std::string& program, const std::string& role, const std::string& args) const {
    std::string env = "env FASTRTPS_DEFAULT_PROFILES_FILE=" + kProfile;
    if (!discovery_server.empty()) env += " ROS_DISCOVERY_SERVER=" + discovery_server;
    return env + " " + program + " " + args + (security.empty() ? "" : " --security " + (security / role).string());
  }
};


// Lines of `log` matching `pattern`.
std::size_t countLines(const std::string& log, const std::regex& pattern) {
  std::istringstream in(log);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += std::regex_search(line, pattern) ? 1 : 0;
  return n;
}

// The /dev/shm files process `pid` has mapped (none on a UDP-only profile).
std::vector<std::string> shmMappings(pid_t pid) {
  std::vector<std::string> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  for (std::string line; std::getline(maps, line);)
    if (const auto at = line.find("/dev/shm/"); at != std::string::npos) files.push_back(line.substr(at));
  return files;
}

class MultiHost : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = scratchDir("multihost-" + name);
    hosts_ = std::make_unique<Hosts>(dir_);
    if (hosts_->unavailable()) GTEST_SKIP() << hosts_->log();  // "netns-hosts: cannot make network namespaces here: ..."
    ASSERT_TRUE(hosts_->ready()) << hosts_->log();
    // Each host has lo and its veth, nothing else: no path to the machine's interfaces.
    for (const char* host : {"tracker", "solver", "io"}) {
      const std::string links = hosts_->output(host, "ip -o link show");
      EXPECT_EQ(countLines(links, std::regex(R"(^\d+: )")), 2u) << host << ":\n" << links;
      EXPECT_NE(links.find(" lo: "), std::string::npos) << links;
      EXPECT_NE(links.find(" eth0@"), std::string::npos) << links;
    }
  }

  std::string solverCommand(const std::string& group, int domain, const std::string& extra = "") const {
    return hosts_->on("solver", deployment_.command(CORT_SOLVER_BIN, "solver",
                                                    "--group " + group + domainArg(domain) + extra));
  }

  // One cort-solver per group on the solver host, started once `tracker` is up (it waits for them
  // with --wait-solvers). Secured, a solver started before the tracker's participant sometimes never
  // completed its handshake with it (1 in 3 runs; Fast DDS 2.9.1).
  std::vector<std::unique_ptr<Child>> startSolvers(Child& tracker, int domain, const fs::path& run,
                                                   const std::string& prefix, const std::string& extra = "") const {
    EXPECT_TRUE(waitForLog(tracker, "cort-tracker: remote groups ")) << tracker.log();
    std::vector<std::unique_ptr<Child>> solvers;
    for (const auto& g : kGroups)
      solvers.push_back(std::make_unique<Child>(solverCommand(g, domain, extra), run / (prefix + g + ".log")));
    return solvers;
  }

  // cort-record on the io host (RUN/out, RUN/record.json), with `options`.
  std::unique_ptr<Child> startRecorder(const fs::path& run, const std::string& frames, int domain,
                                       const std::string& options) const {
    return std::make_unique<Child>(
        hosts_->on("io", deployment_.command(CORT_RECORD_BIN, "recorder",
                                             "-q " + options + " -o " + (run / "out").string() + " --expect-frames " +
                                                 frames + domainArg(domain) + statsArg(run / "record.json"))),
        run / "record.log");
  }

  // cort-tracker on the tracker host, every group remote, with `options` (RUN/tracker.json).
  std::unique_ptr<Child> startTracker(const fs::path& run, const std::string& frames, int domain,
                                      const std::string& options) const {
    return std::make_unique<Child>(
        hosts_->on("tracker", deployment_.command(CORT_TRACKER_BIN, "tracker",
                                                  "-c synthetic --embeddings --join-wait-ms 5000 --remote-groups all " +
                                                      options + " --wait-solvers 30 --wait-subscribers 1 " +
                                                      "--wait-timeout 30 --frames " + frames + domainArg(domain) +
                                                      statsArg(run / "tracker.json"))),
        run / "tracker.log");
  }

  // cort-replay of `scene` on the io host at `pace`.
  std::unique_ptr<Child> startReplay(const fs::path& run, const std::string& scene, const std::string& pace,
                                     int domain) const {
    return std::make_unique<Child>(
        hosts_->on("io", deployment_.command(CORT_REPLAY_BIN, "replay",
                                             scene + " -q " + pace + " --wait-timeout 40" + domainArg(domain))),
        run / "replay.log");
  }

  // Every group remote at full speed with back-pressure: cort-track's file byte for byte.
  // Fast DDS 2.9.1 with DDS Security now and then never completes one participant's handshake
  // (1 run in 3 to 10 here, more often under load): the replay then finds no subscriber, the
  // tracker no solver, or a restarted solver never gets its group back. The phase then runs again with fresh processes, saying so, up to
  // kAttempts times in all; a failure on the last attempt is the test's.
  static constexpr int kAttempts = 3;
  bool handshakeFailed(const Child& replay, const Child& tracker, int attempt) const {
    if (deployment_.security.empty() || attempt + 1 >= kAttempts) return false;
    const bool failed = replay.log().find("fewer than 1 subscriber(s) after") != std::string::npos ||
                        tracker.log().find("warning: no cort-solver for group") != std::string::npos;
    if (failed) std::cerr << "MultiHost: a secure handshake did not complete (Fast DDS 2.9.1): the phase runs again\n";
    return failed;
  }

  // Each phase, run again (up to kAttempts in all) when a secure handshake did not complete
  // (handshakeFailed).
  void sameTracks(int domain) {
    bool retry = true;
    for (int attempt = 0; retry && attempt < kAttempts; ++attempt) expectTheSameTracks(domain, attempt, retry);
  }
  void failoverAndHandBack(int domain) {
    bool retry = true;
    for (int attempt = 0; retry && attempt < kAttempts; ++attempt) expectFailoverAndHandBack(domain, attempt, retry);
  }

  void expectTheSameTracks(int domain, int attempt, bool& retry) {
    retry = false;  // set again below only when a secure handshake did not complete
    const fs::path run = dir_ / ("same" + (attempt > 0 ? "-" + std::to_string(attempt + 1) : std::string()));
    const auto seq = makeScene(run / "scene", 150, 17);
    const std::string scene = sceneArgs(run / "scene");
    const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (run / "track.txt").string());
    ASSERT_EQ(track.exit_code, 0) << track.output;
    const std::string frames = std::to_string(seq.frames.size());

    const auto record = startRecorder(run, frames, domain, "");
    const auto tracker = startTracker(run, frames, domain, "--lossless --solver-timeout-ms 5000");
    const auto solvers = startSolvers(*tracker, domain, run, "solver-");
    const auto replay = startReplay(run, scene, "--max-speed", domain);
    ASSERT_EQ(replay->wait(60s), 0) << replay->log() << tracker->log();
    if ((retry = handshakeFailed(*replay, *tracker, attempt))) return;
    EXPECT_EQ(tracker->wait(60s), 0) << tracker->log();
    EXPECT_EQ(record->wait(60s), 0) << record->log();
    EXPECT_EQ(readFile(run / "out" / "scene.txt"), readFile(run / "track.txt")) << tracker->log();
    const auto tracked = readStats(run / "tracker.json");
    EXPECT_EQ(count(tracked, "frames"), seq.frames.size()) << tracker->log();
    EXPECT_EQ(count(tracked, "failovers"), 0u) << tracker->log();
    EXPECT_EQ(count(tracked, "remote_frames"), kGroups.size() * seq.frames.size()) << tracker->log();
    const auto recorded = readStats(run / "record.json");
    EXPECT_EQ(count(recorded, "frames"), seq.frames.size()) << record->log();
    EXPECT_EQ(count(recorded, "missing_frames"), 0u) << record->log();
    // UDP only: the solvers (still running) map no shared memory, and no host has any.
    for (auto& s : solvers) {
      ASSERT_TRUE(s->running()) << s->log();
      EXPECT_TRUE(shmMappings(s->pid()).empty()) << s->log();
    }
    for (const char* host : {"tracker", "solver", "io"})
      EXPECT_EQ(hosts_->output(host, "ls -A /dev/shm"), "") << host << "'s /dev/shm";
    for (auto& s : solvers) {
      s->signal(SIGINT);
      EXPECT_EQ(s->wait(10s), 0) << s->log();
    }
  }

  // The solver host goes down mid-run (its cable pulled, its solvers killed) and comes back: no
// frame lost, and with state recovery no id changed.
  void expectFailoverAndHandBack(int domain, int attempt, bool& retry) {
    retry = false;  // set again below only when a secure handshake did not complete
    const fs::path run = dir_ / ("failover" + (attempt > 0 ? "-" + std::to_string(attempt + 1) : std::string()));
    // 500 frames at 50 Hz: 10 s. Down at frame 60, back at frame 120; each group is handed back
    // about 1.5 s after its new solver matched (kHandBackDelay), well before frame 500 even on a loaded machine.
    const auto seq = makeScene(run / "scene", 500, 29);
    ASSERT_EQ(seq.frames.size(), 500u);
    const std::string scene = sceneArgs(run / "scene");
    const std::string frames = std::to_string(seq.frames.size());

    const auto record = startRecorder(run, frames, domain, "--echo");
    const auto tracker = startTracker(run, frames, domain, "--solver-timeout-ms 500");
    const auto solvers = startSolvers(*tracker, domain, run, "solver-");
    const auto replay = startReplay(run, scene, "--rate 50", domain);
    const bool mid_run = waitForLog(*record, "scene 60 ", 60s);
    if (!mid_run && (retry = handshakeFailed(*replay, *tracker, attempt))) return;
    ASSERT_TRUE(mid_run) << record->log() << tracker->log();
    hosts_->link("solver", false);
    for (auto& s : solvers) s->signal(SIGKILL);
    for (auto& s : solvers) s->wait(10s);
    ASSERT_TRUE(waitForLog(*record, "scene 120 ")) << record->log() << tracker->log();
    hosts_->link("solver", true);
    std::vector<std::unique_ptr<Child>> back;
    for (const auto& g : kGroups)
      back.push_back(std::make_unique<Child>(solverCommand(g, domain, statsArg(run / ("back-" + g + ".json"))),
                                             run / ("back-" + g + ".log")));
    ASSERT_EQ(replay->wait(60s), 0) << replay->log();
    EXPECT_EQ(tracker->wait(60s), 0) << tracker->log();
    EXPECT_EQ(record->wait(60s), 0) << record->log() << tracker->log();

    const std::string log = tracker->log();
    // A restarted solver whose secure handshake never completed never gets its group back.
    if (!deployment_.security.empty() && attempt + 1 < kAttempts) {
      for (const auto& g : kGroups) {
        if (countLines(log, std::regex("hand-back #[0-9]+: group " + g + ",")) > 0) continue;
        std::cerr << "MultiHost: group " << g << " was not handed back: a secure handshake did not complete "
                  << "(Fast DDS 2.9.1): the phase runs again\n";
        retry = true;
        return;
      }
    }
    const auto tracked = readStats(run / "tracker.json");
    EXPECT_EQ(count(tracked, "frames"), seq.frames.size()) << log;
    EXPECT_GE(count(tracked, "failovers"), kGroups.size()) << log;
    EXPECT_GE(count(tracked, "handbacks"), kGroups.size()) << log;
    for (const auto& g : kGroups) {
      EXPECT_GE(countLines(log, std::regex("failover #[0-9]+: group " + g + ",")), 1u) << g << "\n" << log;
      EXPECT_GE(countLines(log, std::regex("hand-back #[0-9]+: group " + g + ",")), 1u) << g << "\n" << log;
    }
    const auto recorded = readStats(run / "record.json");
    EXPECT_EQ(count(recorded, "frames"), seq.frames.size()) << record->log();
    EXPECT_EQ(count(recorded, "missing_frames"), 0u) << record->log();
    EXPECT_GT(checkRows(run / "out" / "scene.txt", seq.frames.back().number, log), 450u);
    // State recovery: every failover went on from the solvers' published states (sent over UDP
    // from the solver host before it went down) and every hand-back carried the tracks to the
    // new solvers, so not one id changed: the file is cort-track's.
    EXPECT_EQ(count(tracked, "state_losses"), 0u) << log;
    EXPECT_EQ(count(tracked, "state_recoveries"), count(tracked, "failovers")) << log;
    const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (run / "track.txt").string());
    ASSERT_EQ(track.exit_code, 0) << track.output;
    EXPECT_EQ(readFile(run / "out" / "scene.txt"), readFile(run / "track.txt")) << log;
    // The solvers that came back really solved frames after the hand-back.
    for (std::size_t i = 0; i < kGroups.size(); ++i) {
      back[i]->signal(SIGINT);
      EXPECT_EQ(back[i]->wait(10s), 0) << back[i]->log();
      EXPECT_GT(count(readStats(run / ("back-" + kGroups[i] + ".json")), "solved"), 0u) << back[i]->log();
    }
  }

  fs::path dir_;
  std::unique_ptr<Hosts> hosts_;
  Deployment deployment_;
};

// Fast DDS's simple discovery: multicast on the hosts' links.
TEST_F(MultiHost, MulticastDiscovery) {
  sameTracks(20);
  failoverAndHandBack(21);
}

// A discovery server on the bridge's own namespace (10.77.0.254); every process is its client.
TEST_F(MultiHost, DiscoveryServer) {
  // `fastdds discovery` is a Python wrapper that runs this program as its child (and leaves it
  // running when it is killed): run the server itself, so that its pid is the Child's.
  const std::string server_program = "/usr/bin/fast-discovery-server";
  if (!fs::exists(server_program))
    GTEST_SKIP() << server_program << " (`fastdds discovery`, Debian fastdds-tools) is missing: no discovery server";
  deployment_.discovery_server = "10.77.0.254:11811";
  Child server(hosts_->on("switch", "env -u FASTRTPS_DEFAULT_PROFILES_FILE " + server_program +
                                        " -i 0 -l 10.77.0.254 -p 11811"),
               dir_ / "discovery-server.log");
  // Listening once its UDP port (11811 = 0x2E23) is bound on the switch.
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (hosts_->output("switch", "cat /proc/net/udp").find(":2E23 ") == std::string::npos) {
    ASSERT_TRUE(server.running()) << server.log();
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the discovery server did not start: " << server.log();
    std::this_thread::sleep_for(50ms);
  }
  sameTracks(22);
  // Clients of the server: none of the tracker host's sockets joined the discovery multicast group.
  const std::string igmp = hosts_->output("tracker", "cat /proc/net/igmp");
  EXPECT_EQ(igmp.find("0100FFEF"), std::string::npos) << igmp;
  failoverAndHandBack(23);
  ASSERT_TRUE(server.running()) << server.log();
}

// DDS Security: every process authenticated by the deployment's CA, with its role's permissions.
TEST_F(MultiHost, Secured) {
  const auto made = runCommand(std::string(CORT_SOURCE_DIR) + "/deploy/security/make-security.sh " +
                               (dir_ / "sec").string());
  ASSERT_EQ(made.exit_code, 0) << made.output;
  deployment_.security = dir_ / "sec";
  sameTracks(24);
  failoverAndHandBack(25);
}

}  // namespace
