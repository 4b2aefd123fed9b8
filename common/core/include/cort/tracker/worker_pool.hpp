#pragma once
// A fixed pool of threads that runs batches of independent tasks: the Executor the Tracker uses
// for its class groups and a large group's work items, and that the tracker service
// shares between its streams.
//
// The calling thread works too, so `threads` = 2 means one extra thread. Workers spin briefly
// before sleeping: a frame's tasks take microseconds, and waking a sleeping thread costs about as
// much as solving a class.
//
// Several batches may be open at once: batches from several threads, and batches started inside
// a task (a stream task whose Tracker runs its groups, a group whose solver runs its components).
// Idle workers take tasks from the newest open batch (the innermost work first). The caller of
// run() takes its own batch's tasks until none is left; while the ones other threads took are
// still running it helps with batches opened after its own (those its tasks' nested batches
// open), then waits; a batch opened while it waits wakes it to help again (a thread whose group
// is done helps the group still running). A thread only waits at the top of its own stack, for tasks that other
// threads are running, so nesting cannot deadlock; the threads are the pool's and the callers'.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "cort/tracker/executor.hpp"

namespace cort {

class WorkerPool final : public Executor {
 public:
  // threads <= 1 runs every task inline on the caller.
  explicit WorkerPool(int threads);
  ~WorkerPool() override;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void run(int count, const std::function<void(int)>& task) override;
  int threads() const override { return static_cast<int>(workers_.size()) + 1; }
  bool hasIdleThread() const override { return idle_.load(std::memory_order_relaxed) > 0; }

 private:
  struct Batch;
  void workerLoop();
  // Takes one task of `batch`, or (batch null) of the newest open batch opened at or after
  // `since`; runs it and returns true, or returns false when there is none. Locks mutex_.
  bool runOne(Batch* batch, std::uint64_t since);
  void publishOpen();  // open_count_ and newest_open_ from open_ (under mutex_)

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;  // workers: a batch opened, or stop
  std::condition_variable done_;  // callers: a task of theirs finished
  std::vector<Batch*> open_;      // batches with tasks not yet taken, oldest first (under mutex_)
  std::atomic<int> open_count_{0};
  std::atomic<std::uint64_t> newest_open_{0};  // 1 + the newest open batch's sequence; 0: none
  std::uint64_t next_sequence_ = 0;  // under mutex_
  std::atomic<int> idle_{0};  // workers looking for a task, and callers waiting for theirs
  int waiting_callers_ = 0;          // callers of run() asleep on done_ (under mutex_)
  bool stop_ = false;
};

// Threads to use for a configured value: 0 = one per core (at least 1).
int resolveThreadCount(int configured);

}  // namespace cort
