#include "solver_processes.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cort/dds/stale_shared_memory.hpp"

namespace cort::service {

namespace {
using Clock = std::chrono::steady_clock;

// The program's path: as given when it has a slash, else the first executable on PATH (looked
// up here: between fork and exec only async-signal-safe calls are allowed).
std::string resolveProgram(const std::string& program) {
  if (program.find('/') != std::string::npos) return access(program.c_str(), X_OK) == 0 ? program : "";
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

std::string describeExit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + strsignal(WTERMSIG(status));
  return "stopped";
}

std::string seconds(std::chrono::milliseconds d) {
  std::ostringstream s;
  s << static_cast<double>(d.count()) / 1000.0;
  return s.str();
}
}  // namespace

SolverProcesses::SolverProcesses(SolverProcessOptions options, std::ostream& log)
    : options_(std::move(options)), log_(log), self_(getpid()) {
  const std::string program = resolveProgram(options_.program);
  if (program.empty())
    throw std::runtime_error("--solver-program " + options_.program + ": not found, or not executable");
  options_.program = program;
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (!options_.cores.empty() && sched_getaffinity(0, sizeof allowed, &allowed) != 0)
    throw std::runtime_error("--solver-cores: cannot read this process's CPU affinity");
  for (int core : options_.cores) {
    if (core < 0 || core >= CPU_SETSIZE || !CPU_ISSET(core, &allowed)) {
      std::string list;
      for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &allowed)) list += (list.empty() ? "" : ",") + std::to_string(c);
      throw std::invalid_argument("--solver-cores: core " + std::to_string(core) +
                                  " is not one cort-tracker may run on (allowed: " + list + ")");
    }
  }
  for (std::size_t k = 0; k < options_.groups.size(); ++k) {
    Child c;
    c.group = options_.groups[k];
    if (!options_.cores.empty()) c.core = options_.cores[k % options_.cores.size()];
    children_.push_back(c);
  }
  // Every fork and every signal to a child happens on the supervisor thread: a child's
  // parent-death signal follows the thread that forked it, and this one ends only after it has
  // stopped them (a second SIGTERM would make a solver skip its clean shutdown).
  std::unique_lock<std::mutex> lock(mutex_);
  supervisor_ = std::thread([this] { supervise(); });
  wake_.wait(lock, [&] { return started_; });
  for (const Child& c : children_) {
    if (c.pid > 0) continue;
    lock.unlock();
    stop();
    throw std::runtime_error("cannot start cort-solver for group " + c.group + " (fork failed)");
  }
}

SolverProcesses::~SolverProcesses() { stop(); }

pid_t SolverProcesses::spawn(const Child& child) const {
  std::vector<std::string> args = {options_.program, "--group", child.group, "--domain", std::to_string(options_.domain),
                                   "--spawned-by", std::to_string(self_)};
  if (!options_.security.empty()) args.insert(args.end(), {"--security", options_.security});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // The child: only async-signal-safe calls until exec.
  // SIGHUP, not SIGTERM: the kernel may send it more than once (once per thread of the dying
  // tracker), and a second SIGTERM would cut the solver's clean shutdown short.
  prctl(PR_SET_PDEATHSIG, SIGHUP);
  if (getppid() != self_) _exit(127);  // the tracker died before the line above
  // None of the tracker's descriptors: Fast DDS's shared-memory lock files among them would keep
  // the tracker's segments locked, as if alive, for as long as a solver runs.
  if (syscall(SYS_close_range, 3U, ~0U, 0U) != 0)
    for (int fd = 3; fd < 65536; ++fd) close(fd);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);  // not the tracker thread's mask
  if (child.core >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(child.core, &set);
    sched_setaffinity(0, sizeof set, &set);
  }
  execv(argv[0], argv.data());
  _exit(127);
}

void SolverProcesses::supervise() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    const auto now = Clock::now();
    for (Child& c : children_) {
      if (c.pid > 0) {
        int status = 0;
        if (waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
        // A death soon after a start doubles the wait: a solver that cannot start is retried.
        c.backoff = now - c.started < options_.stable_after
                        ? std::min(options_.max_backoff, c.backoff.count() == 0 ? options_.first_backoff : 2 * c.backoff)
                        : options_.first_backoff;
        c.restart_at = now + c.backoff;
        log_ << ("cort-tracker: cort-solver for group " + c.group + " (pid " + std::to_string(c.pid) + ") " +
                 describeExit(status) + "; its frames are solved here until it is back; restarting it in " +
                 seconds(c.backoff) + " s\n");
        c.pid = 0;
        // A solver that was killed could not remove its shared-memory files: they are stale now.
        if (WIFSIGNALED(status)) {
          const dds::StaleSharedMemory removed = dds::removeStaleSharedMemory();
          if (removed.segments + removed.ports > 0)
            log_ << ("cort-tracker: removed " + std::to_string(removed.segments) + " stale shared-memory segment(s) and " +
                     std::to_string(removed.ports) + " port(s)\n");
        }
      }
      if (c.pid == 0 && now >= c.restart_at) {
        const pid_t pid = spawn(c);
        if (pid < 0) {
          c.restart_at = now + std::max(options_.first_backoff, c.backoff);
          continue;
        }
        c.pid = pid;
        c.started = now;
        if (started_) ++restarts_;
        log_ << ("cort-tracker: " + std::string(started_ ? "restarted" : "started") + " cort-solver for group " +
                 c.group + " (pid " + std::to_string(pid) +
                 (c.core >= 0 ? ", core " + std::to_string(c.core) : std::string()) + ")\n");
      }
    }
    if (!started_) {
      started_ = true;
      wake_.notify_all();
    }
    wake_.wait_for(lock, std::chrono::milliseconds(100));
  }
  // Stop: one SIGTERM each (a second would cut a solver's clean shutdown short), SIGKILL for
  // what is still running after stop_grace.
  for (const Child& c : children_)
    if (c.pid > 0) kill(c.pid, SIGTERM);
  const auto deadline = Clock::now() + options_.stop_grace;
  for (Child& c : children_) {
    while (c.pid > 0) {
      int status = 0;
      const pid_t r = waitpid(c.pid, &status, WNOHANG);
      if (r == c.pid || (r < 0 && errno != EINTR)) {
        c.pid = 0;
        break;
      }
      if (Clock::now() >= deadline) {
        kill(c.pid, SIGKILL);
        waitpid(c.pid, &status, 0);
        log_ << ("cort-tracker: cort-solver for group " + c.group + " did not stop within " +
                 seconds(options_.stop_grace) + " s; killed\n");
        c.pid = 0;
        break;
      }
      lock.unlock();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      lock.lock();
    }
  }
}

void SolverProcesses::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (supervisor_.joinable()) supervisor_.join();
}

std::uint64_t SolverProcesses::restarts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return restarts_;
}

}  // namespace cort::service
