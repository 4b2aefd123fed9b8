// Type=notify readiness (deploy/systemd, docs/operating.md): cort-tracker and cort-solver send
// READY=1 through $NOTIFY_SOCKET once started up, and STOPPING=1 when they stop, as systemd's
// sd_notify protocol has it (one datagram of KEY=VALUE lines on a unix socket). The test is
// systemd's side: it opens the datagram socket, runs the process with NOTIFY_SOCKET naming it,
// and reads what arrives. Domains 30-32 and 34, one per test (ctest runs them at once).
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "integration/child_process.hpp"
#include "integration/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using Child = cort::testing::ChildProcess;

// systemd's end of NOTIFY_SOCKET: a bound AF_UNIX datagram socket.
class NotifySocket {
 public:
  explicit NotifySocket(const fs::path& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
    fs::remove(path);
    bound_ = fd_ >= 0 && path.string().size() < sizeof(address.sun_path) &&
             ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
  }
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
    fs::remove(path_);
  }
  bool bound() const { return bound_; }
  const fs::path& path() const { return path_; }

  // The messages received until one contains `line` (a whole line), or until `timeout` (a bound
  // on a hung process, not a measurement): every message received, concatenated; `found`
  // false when the line never came.
  std::string receiveUntil(const std::string& line, std::chrono::milliseconds timeout, bool& found) {
    std::string all;
    found = false;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buffer[4096];
      const ssize_t n = ::recv(fd_, buffer, sizeof(buffer), 0);
      if (n <= 0) continue;
      const std::string message(buffer, static_cast<std::size_t>(n));
      all += message + "\n--\n";
      if (("\n" + message + "\n").find("\n" + line + "\n") != std::string::npos) {
        found = true;
        break;
      }
    }
    return all;
  }

 private:
  fs::path path_;
  int fd_ = -1;
  bool bound_ = false;
};

std::string domainEnv(int domain) { return "CORT_DOMAIN_ID=" + std::to_string(domain) + " "; }

TEST(SystemdNotify, TrackerSaysReadyOnceStartedAndStoppingAtStop) {
  const fs::path dir = cort::testing::scratchDir("notify-tracker");
  NotifySocket socket(fs::temp_directory_path() / ("cort-notify-" + std::to_string(::getpid()) + "-t.sock"));
  ASSERT_TRUE(socket.bound()) << socket.path();
  Child tracker("/usr/bin/env NOTIFY_SOCKET=" + socket.path().string() + " " + domainEnv(30) + CORT_TRACKER_BIN +
                    " -c synthetic",
                dir / "tracker.log");
  bool found = false;
  std::string received = socket.receiveUntil("READY=1", std::chrono::seconds(60), found);
  ASSERT_TRUE(found) << received << tracker.log();
  EXPECT_NE(received.find("STATUS=tracking on domain 30"), std::string::npos) << received;
  EXPECT_EQ(received.find("STOPPING=1"), std::string::npos) << received;
  tracker.signal(SIGTERM);
  received = socket.receiveUntil("STOPPING=1", std::chrono::seconds(30), found);
  EXPECT_TRUE(found) << received << tracker.log();
  EXPECT_EQ(tracker.wait(std::chrono::seconds(30)), 0) << tracker.log();
}

// With remote groups, ready means their solvers are matched: the status names them. The solver
// is ready once it serves its group (it adopted the tracker's configuration).
TEST(SystemdNotify, TrackerWithRemoteSolversIsReadyOnceTheyAreMatched) {
  const fs::path dir = cort::testing::scratchDir("notify-remote");
  NotifySocket tracker_socket(fs::temp_directory_path() / ("cort-notify-" + std::to_string(::getpid()) + "-r.sock"));
  NotifySocket solver_socket(fs::temp_directory_path() / ("cort-notify-" + std::to_string(::getpid()) + "-s.sock"));
  ASSERT_TRUE(tracker_socket.bound() && solver_socket.bound());
  Child solver("/usr/bin/env NOTIFY_SOCKET=" + solver_socket.path().string() + " " + domainEnv(31) + CORT_SOLVER_BIN +
                   " --group Car --wait-config 60",
               dir / "solver.log");
  Child tracker("/usr/bin/env NOTIFY_SOCKET=" + tracker_socket.path().string() + " " + domainEnv(31) + CORT_TRACKER_BIN +
                    " -c synthetic --remote-groups Car --wait-solvers 60",
                dir / "tracker.log");
  bool found = false;
  std::string received = tracker_socket.receiveUntil("READY=1", std::chrono::seconds(90), found);
  ASSERT_TRUE(found) << received << tracker.log() << solver.log();
  EXPECT_NE(received.find("remote groups Car matched"), std::string::npos) << received;
  EXPECT_EQ(received.find("no solver for"), std::string::npos) << received;
  received = solver_socket.receiveUntil("READY=1", std::chrono::seconds(30), found);
  ASSERT_TRUE(found) << received << solver.log();
  EXPECT_NE(received.find("STATUS=serving group Car on domain 31"), std::string::npos) << received;
  tracker.signal(SIGTERM);
  solver.signal(SIGTERM);
  received = solver_socket.receiveUntil("STOPPING=1", std::chrono::seconds(30), found);
  EXPECT_TRUE(found) << received << solver.log();
  EXPECT_EQ(tracker.wait(std::chrono::seconds(30)), 0) << tracker.log();
  EXPECT_EQ(solver.wait(std::chrono::seconds(30)), 0) << solver.log();
}

// A group whose solver never came is solved here: still ready (the tracker tracks), and the
// status says which group is local.
TEST(SystemdNotify, ASolverThatDidNotComeIsNamedInTheReadyStatus) {
  const fs::path dir = cort::testing::scratchDir("notify-missing");
  NotifySocket socket(fs::temp_directory_path() / ("cort-notify-" + std::to_string(::getpid()) + "-m.sock"));
  ASSERT_TRUE(socket.bound());
  Child tracker("/usr/bin/env NOTIFY_SOCKET=" + socket.path().string() + " " + domainEnv(32) + CORT_TRACKER_BIN +
                    " -c synthetic --remote-groups Pedestrian --wait-solvers 0.2",
                dir / "tracker.log");
  bool found = false;
  const std::string received = socket.receiveUntil("READY=1", std::chrono::seconds(60), found);
  ASSERT_TRUE(found) << received << tracker.log();
  EXPECT_NE(received.find("no solver for Pedestrian (solved here until one appears)"), std::string::npos) << received;
}

// A NOTIFY_SOCKET nobody listens on costs one warning, not the process: it goes on and stops
// cleanly.
TEST(SystemdNotify, AnUnreachableSocketIsAWarningOnly) {
  const fs::path dir = cort::testing::scratchDir("notify-unreachable");
  const std::string warning = "cannot notify systemd through NOTIFY_SOCKET=" + (dir / "nobody.sock").string();
  Child tracker("/usr/bin/env NOTIFY_SOCKET=" + (dir / "nobody.sock").string() + " " + domainEnv(34) +
                    CORT_TRACKER_BIN + " -c synthetic",
                dir / "tracker.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (tracker.log().find(warning) == std::string::npos && tracker.running() &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(tracker.running()) << tracker.log();
  EXPECT_NE(tracker.log().find(warning), std::string::npos) << tracker.log();
  tracker.signal(SIGTERM);
  EXPECT_EQ(tracker.wait(std::chrono::seconds(30)), 0) << tracker.log();
  const std::string log = tracker.log();
  EXPECT_EQ(log.find(warning), log.rfind(warning)) << "warned more than once:\n" << log;
}

}  // namespace
