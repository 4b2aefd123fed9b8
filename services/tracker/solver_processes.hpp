#pragma once
// SolverProcesses: the cort-solver processes cort-tracker --spawn-solvers starts itself, one per
// remote class group, as the design asks ("a tracker that spawns one solver worker per class
// topic"). Each is optionally pinned to a core, restarted when it dies (the tracker fails the
// group over to a local solver meanwhile and hands it back once the new process announces
// itself, as for any remote solver), and stopped when the tracker stops.
//
// No orphans: each child gets SIGHUP from the kernel when the tracker dies, however it dies
// (PR_SET_PDEATHSIG), and shuts down cleanly. It is also told the tracker's pid (--spawned-by):
// if the tracker was killed, the child removes the shared-memory files the tracker left behind
// (dds/stale_shared_memory.hpp).

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

namespace cort::service {

struct SolverProcessOptions {
  std::string program;              // cort-solver (a path, or a name looked up on PATH)
  std::vector<std::string> groups;  // one process per group
  std::vector<int> cores;           // empty: not pinned; else group k runs on cores[k % size]
  int domain = 0;
  std::string security;             // --security DIR for the children: the solver role's ("" = none)
  // After a death, the restart waits first_backoff, doubled for each death within
  // stable_after of its start, at most max_backoff: a solver that cannot start is retried, not
  // respawned in a loop.
  std::chrono::milliseconds first_backoff{500}, max_backoff{30000}, stable_after{10000};
  std::chrono::milliseconds stop_grace{3000};  // SIGTERM, then SIGKILL after this
};

class SolverProcesses {
 public:
  // Starts every group's process. Throws std::invalid_argument for a core this process may not
  // run on, std::runtime_error when a process cannot be started.
  SolverProcesses(SolverProcessOptions options, std::ostream& log);
  ~SolverProcesses();
  SolverProcesses(const SolverProcesses&) = delete;
  SolverProcesses& operator=(const SolverProcesses&) = delete;

  // Stops the supervision and the processes (SIGTERM, SIGKILL after stop_grace) and reaps them.
  void stop();
  std::uint64_t restarts() const;

 private:
  struct Child {
    std::string group;
    int core = -1;
    pid_t pid = 0;
    std::chrono::steady_clock::time_point started, restart_at;
    std::chrono::milliseconds backoff{0};
  };
  pid_t spawn(const Child& child) const;  // fork + exec; -1 when fork fails
  void supervise();

  SolverProcessOptions options_;
  std::ostream& log_;
  pid_t self_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<Child> children_;  // under mutex_
  std::uint64_t restarts_ = 0;   // under mutex_
  bool started_ = false;         // the first start of every child was tried (under mutex_)
  bool stopping_ = false;        // under mutex_
  std::thread supervisor_;
};

}  // namespace cort::service
