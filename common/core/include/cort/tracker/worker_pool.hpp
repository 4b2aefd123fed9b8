#pragma once
// A fixed pool of threads that runs one batch of independent tasks at a time (a parallel for).
//
// The tracker hands it one task per class group each frame. The calling thread works too, so
// `threads` = 2 means one extra thread. Workers spin briefly before sleeping: a frame's tasks
// take microseconds, and waking a sleeping thread costs about as much as solving a class.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cort {

class WorkerPool {
 public:
  // threads <= 1 runs every task inline on the caller.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Runs task(0) .. task(count - 1), each exactly once, and returns when all are done. The first
  // exception a task throws is rethrown here after the batch finishes.
  void run(int count, const std::function<void(int)>& task);
  // The same batch on the calling thread only.
  static void runInline(int count, const std::function<void(int)>& task);

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void workerLoop();
  void drain();

  std::vector<std::thread> workers_;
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
