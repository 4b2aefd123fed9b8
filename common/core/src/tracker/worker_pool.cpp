#include "cort/tracker/worker_pool.hpp"

#include <algorithm>
#include <utility>

namespace cort {

namespace {
// Polling before a worker blocks: covers the gap between two frames of a 10-detection scene
// without burning a core when the tracker is idle. A pause instruction takes about 10 cycles on
// older x86 cores and over 100 on recent ones: on this project's 2-core machines the 20,000
// measured about 350 us.
constexpr int kSpinIterations = 20000;

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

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

// Lives on its caller's stack for the whole of run(); workers reach it only through open_, and
// the caller returns only after every task has finished (unfinished == 0).
struct WorkerPool::Batch {
  const std::function<void(int)>* task = nullptr;
  int count = 0;
  int next = 0;                   // the next task to take (under mutex_)
  std::atomic<int> unfinished{0};
  std::exception_ptr error;       // the first exception (under mutex_)
  std::uint64_t sequence = 0;     // opening order
};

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
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorkerPool::publishOpen() {
  open_count_.store(static_cast<int>(open_.size()), std::memory_order_release);
  newest_open_.store(open_.empty() ? 0 : open_.back()->sequence + 1, std::memory_order_release);
}

bool WorkerPool::runOne(Batch* batch, std::uint64_t since) {
  Batch* b = batch;
  int i = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (b == nullptr) {
      if (open_.empty() || open_.back()->sequence < since) return false;
      b = open_.back();
    } else if (b->next >= b->count) {
      return false;
    }
    i = b->next++;
    if (b->next == b->count) {
      open_.erase(std::find(open_.begin(), open_.end(), b));
      publishOpen();
    }
  }
  try {
    (*b->task)(i);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!b->error) b->error = std::current_exception();
  }
  // The last access to *b: once unfinished reaches 0 its caller may return and end it.
  if (b->unfinished.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_.notify_all();
  }
  return true;
}

void WorkerPool::run(int count, const std::function<void(int)>& task) {
  if (count <= 0) return;
  if (count == 1 || workers_.empty()) return runHere(count, task);
  Batch batch;
  batch.task = &task;
  batch.count = count;
  batch.unfinished.store(count, std::memory_order_relaxed);
  bool callers_waiting = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    batch.sequence = next_sequence_++;
    open_.push_back(&batch);
    publishOpen();
    callers_waiting = waiting_callers_ > 0;
  }
  // A caller asleep in its wait helps with batches opened after its own (this one may be a
  // nested batch of its task): wake it, or the batch's tasks wait for its own caller alone.
  if (callers_waiting) done_.notify_all();
  // Wake only the sleepers the batch can use (the caller takes a task too). Workers still
  // spinning join on their own.
  if (count - 1 >= static_cast<int>(workers_.size())) {
    wake_.notify_all();
  } else {
    for (int i = 1; i < count; ++i) wake_.notify_one();
  }
  while (runOne(&batch, 0)) {
  }
  // The tasks other threads took: help with the batches opened since (their nested batches
  // among them), then wait.
  // Idle meanwhile (hasIdleThread), except while helping.
  const bool waits = batch.unfinished.load(std::memory_order_acquire) != 0;
  if (waits) idle_.fetch_add(1, std::memory_order_relaxed);
  for (int spin = 0; batch.unfinished.load(std::memory_order_acquire) != 0; ++spin) {
    // (Checked without the lock first: the workers take their tasks under it.)
    if (newest_open_.load(std::memory_order_acquire) > batch.sequence + 1) {
      idle_.fetch_sub(1, std::memory_order_relaxed);
      const bool ran = runOne(nullptr, batch.sequence + 1);
      idle_.fetch_add(1, std::memory_order_relaxed);
      if (ran) {
        spin = 0;
        continue;
      }
    }
    if (spin < kSpinIterations) {
      cpuRelax();
      continue;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    ++waiting_callers_;
    done_.wait(lock, [&] {
      return batch.unfinished.load(std::memory_order_acquire) == 0 ||
             (!open_.empty() && open_.back()->sequence > batch.sequence);
    });
    --waiting_callers_;
    spin = 0;
  }
  if (waits) idle_.fetch_sub(1, std::memory_order_relaxed);
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    error = std::exchange(batch.error, nullptr);
  }
  if (error) std::rethrow_exception(error);
}

void WorkerPool::workerLoop() {
  while (true) {
    idle_.fetch_add(1, std::memory_order_relaxed);
    for (int spin = 0; open_count_.load(std::memory_order_acquire) == 0 && spin < kSpinIterations; ++spin) cpuRelax();
    idle_.fetch_sub(1, std::memory_order_relaxed);
    if (runOne(nullptr, 0)) continue;
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stop_ || !open_.empty(); });
    if (stop_) return;
  }
}

}  // namespace cort
