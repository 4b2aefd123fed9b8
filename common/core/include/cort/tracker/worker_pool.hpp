#pragma once
// A fixed pool of threads that runs one batch of independent tasks at a time: the Executor the
// Tracker uses for its class groups, and that the tracker service shares between its streams.
//
// The calling thread works too, so `threads` = 2 means one extra thread. Workers spin briefly
// before sleeping: a frame's tasks take microseconds, and waking a sleeping thread costs about as
// much as solving a class.
//
// One batch runs at a time. A batch started while another runs (from another thread, or from
// inside one of its tasks: a stream task whose Tracker runs its groups) runs inline on its
// caller; it never waits for the pool, so nesting cannot deadlock. A batch of one task runs
// inline too, but not as a task: a batch it starts may still use the pool.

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

 private:
  void workerLoop();
  void drain();

  std::vector<std::thread> workers_;
  std::mutex batch_;  // held by the caller whose batch the workers run
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> next_{0};
  std::atomic<int> remaining_{0};
  std::atomic<int> active_workers_{0};
  int count_ = 0;
  const std::function<void(int)>* task_ = nullptr;
  std::exception_ptr error_;
  bool stop_ = false;
};

// Threads to use for a configured value: 0 = one per core (at least 1).
int resolveThreadCount(int configured);

}  // namespace cort
