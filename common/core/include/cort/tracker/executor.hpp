#pragma once
// Executor: runs a batch of independent tasks (a parallel for). The Tracker runs its class groups
// on one, and the tracker service runs its streams on the same one (WorkerPool, worker_pool.hpp),
// so 64 streams share one set of threads instead of owning 64 pools.

#include <functional>

namespace cort {

class Executor {
 public:
  virtual ~Executor() = default;

  // Runs task(0) .. task(count - 1), each exactly once, and returns when all are done; the first
  // exception a task throws is rethrown after the whole batch ran. The tasks must be independent:
  // which thread runs which task, and in what order, must not change any result. Safe to call
  // from several threads at once and from inside a task (a nested batch): the caller always runs
  // tasks of its own batch, so a batch finishes even when no other thread is free.
  virtual void run(int count, const std::function<void(int)>& task) = 0;

  // How many threads may run one batch's tasks at once, the caller included.
  virtual int threads() const = 0;

  // Whether a thread other than the caller is idle now, waiting for tasks: a hint for work that
  // splits only to use an idle core (ClassSolver's work items), where a batch nobody else takes
  // costs its hand-off and, if another thread takes a task and is then preempted, a wait for it.
  // Never a reason for a different result.
  virtual bool hasIdleThread() const { return threads() > 1; }
};

}  // namespace cort
