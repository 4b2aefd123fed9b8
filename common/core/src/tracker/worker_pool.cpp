#include "cort/tracker/worker_pool.hpp"

#include <algorithm>
#include <utility>

namespace cort {

namespace {
// About 20-50 us of polling before a worker blocks: covers the gap between two frames of a
// 10-detection scene without burning a core when the tracker is idle.
constexpr int kSpinIterations = 20000;

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Set while this thread runs a task of a distributed batch (of any pool): a batch it starts then
// runs inline, since the threads it would wait for may be busy with its own parent batch.
thread_local bool t_in_task = false;

// The batch on the calling thread alone, with the pool's exception rule: every task runs, the
// first exception is rethrown at the end.
void runHere(int count, const std::function<void(int)>& task) {
  std::exception_ptr error;
  for (int i = 0; i < count; ++i) {
    try {
      task(i);
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}
}  // namespace

int resolveThreadCount(int configured) {
  if (configured > 0) return configured;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

WorkerPool::WorkerPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { workerLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::drain() {
  while (true) {
    const int i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= count_) return;
    const bool was_in_task = std::exchange(t_in_task, true);
    try {
      (*task_)(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    t_in_task = was_in_task;
    if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);
      done_.notify_all();
    }
  }
}

void WorkerPool::run(int count, const std::function<void(int)>& task) {
  if (count <= 0) return;
  if (count == 1 || workers_.empty() || t_in_task) return runHere(count, task);
  std::unique_lock<std::mutex> batch(batch_, std::try_to_lock);
  if (!batch.owns_lock()) return runHere(count, task);  // another thread's batch has the workers
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    count_ = count;
    error_ = nullptr;
    next_.store(0, std::memory_order_relaxed);
    remaining_.store(count, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
  }
  // Wake only the sleepers the batch can use (the caller takes a task too): a pool shared by many
  // streams is sized for all of them, and a woken worker spins after the batch. Workers still
  // spinning from the last batch join on their own.
  if (count - 1 >= static_cast<int>(workers_.size())) {
    wake_.notify_all();
  } else {
    for (int i = 1; i < count; ++i) wake_.notify_one();
  }
  drain();
  // Wait for the tasks other threads took, and for every worker to leave drain() so that the
  // next batch cannot be confused with this one.
  for (int spin = 0; spin < kSpinIterations; ++spin) {
    if (remaining_.load(std::memory_order_acquire) == 0 &&
        active_workers_.load(std::memory_order_acquire) == 0) {
      break;
    }
    cpuRelax();
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] {
      return remaining_.load(std::memory_order_acquire) == 0 &&
             active_workers_.load(std::memory_order_acquire) == 0;
    });
    task_ = nullptr;
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }
}

void WorkerPool::workerLoop() {
  std::uint64_t seen = 0;
  while (true) {
    std::uint64_t gen = generation_.load(std::memory_order_acquire);
    for (int spin = 0; gen == seen && spin < kSpinIterations; ++spin) {
      cpuRelax();
      gen = generation_.load(std::memory_order_acquire);
    }
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_.load(std::memory_order_acquire) != seen; });
      if (stop_) return;
      seen = generation_.load(std::memory_order_acquire);
      // A worker that wakes after its batch finished must not touch the next one: run() only
      // starts a batch after every active worker has left, and this check is under the lock.
      if (remaining_.load(std::memory_order_acquire) == 0) continue;
      active_workers_.fetch_add(1, std::memory_order_acq_rel);
    }
    drain();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      active_workers_.fetch_sub(1, std::memory_order_acq_rel);
    }
    done_.notify_all();
  }
}

}  // namespace cort
