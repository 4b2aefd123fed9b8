#pragma once
// ChildProcess: a program the integration tests run in the background, its stdout and stderr going
// to a log file. It is always reaped: the destructor stops it (SIGTERM, so the tools shut down
// cleanly and leave nothing in /dev/shm; SIGKILL after 3 s) when the test did not wait for it,
// also when an assertion fails.

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "integration/run_command.hpp"

namespace cort::testing {

class ChildProcess {
 public:
  // `command` runs through /bin/sh (exec'd, so the pid is the command's own).
  ChildProcess(const std::string& command, const std::filesystem::path& log)
      : ChildProcess(std::vector<std::string>{"/bin/sh", "-c", "exec " + command}, log) {}

  // `argv[0]` is the program's path.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log) : log_(log) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const std::string log_path = log.string();
    pid_ = ::fork();
    if (pid_ == 0) {
      // Only async-signal-safe calls between fork and exec.
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
      ::execv(args[0], args.data());
      ::_exit(127);
    }
  }
  ~ChildProcess() { stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0 || exited_; }
  bool running() {
    poll();
    return pid_ > 0;
  }

  // The exit code (-1 when a signal ended it), or -1 after `timeout` if it is still running (it is
  // then stopped).
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (pid_ > 0) {
      if (poll()) break;
      if (std::chrono::steady_clock::now() > deadline) {
        stop();
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exit_code_;
  }

  pid_t pid() const { return pid_; }  // -1 once it has exited
  void signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  std::string log() const { return readFile(log_); }
  const std::filesystem::path& logPath() const { return log_; }

 private:
  // True once the process has exited (and was reaped).
  bool poll() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    pid_ = -1;
    exited_ = true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return true;
  }

  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 150; ++i) {
      if (poll()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    exited_ = true;
    exit_code_ = -1;
  }

  std::filesystem::path log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
};

}  // namespace cort::testing
