#pragma once
// A bounded, thread-safe FIFO between a DDS listener thread and the thread that processes samples.
//
// When full, the OLDEST element is dropped and counted: a real-time consumer that fell behind
// should see the newest frames, and the listener thread must never block (a blocked listener
// stalls Fast DDS's reception for every reader sharing it).
//
// How pop() waits (WaitMode): Block sleeps on a condition variable, costing one thread wake-up
// per sample: on the 2-core VMs we measure on, ~0.3 ms at p50 once a core has gone idle at
// 10 Hz. Spin polls, yielding the core between polls: no wake-up, at the price of a core kept
// busy while waiting. For a dedicated core and low rates only (docs/results.md has both).

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace cort::dds {

enum class WaitMode { Block, Spin };

template <class T>
class BlockingQueue {
 public:
  explicit BlockingQueue(std::size_t capacity) : capacity_(capacity) {
    if (capacity_ == 0) throw std::invalid_argument("BlockingQueue capacity must be positive");
  }

  // Never blocks. Returns false when an old element had to be dropped to make room.
  bool push(T value) {
    bool dropped = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (items_.size() >= capacity_) {
        items_.pop_front();
        ++dropped_;
        dropped = true;
      }
      items_.push_back(std::move(value));
    }
    ready_.notify_one();
    return !dropped;
  }

  // The oldest element, or nothing after `timeout` or once close() was called and the queue is
  // empty. A zero (or negative) timeout never waits: a condition variable's wait with an expired
  // deadline still enters the kernel, and cort-record's per-message poll of its second topic
  // then cost a context switch per message (measured: 24,000 against 4,100 for 20,000 frames,
  // and a quarter of the recorder's throughput).
  template <class Rep, class Period>
  std::optional<T> pop(std::chrono::duration<Rep, Period> timeout) {
    if (timeout <= std::chrono::duration<Rep, Period>::zero()) return tryPop();
    if (wait_mode_ == WaitMode::Spin) return spinPop(std::chrono::steady_clock::now() + timeout);
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return !items_.empty() || closed_; })) return std::nullopt;
    if (items_.empty()) return std::nullopt;
    T value = std::move(items_.front());
    items_.pop_front();
    return value;
  }

  // Wakes every waiting pop(), e.g. on shutdown.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_.size();
  }
  std::size_t capacity() const { return capacity_; }
  // Set before the consumer starts popping.
  void setWaitMode(WaitMode mode) { wait_mode_ = mode; }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  std::optional<T> tryPop() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (items_.empty()) return std::nullopt;
    T value = std::move(items_.front());
    items_.pop_front();
    return value;
  }

  std::optional<T> spinPop(std::chrono::steady_clock::time_point deadline) {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!items_.empty()) {
          T value = std::move(items_.front());
          items_.pop_front();
          return value;
        }
        if (closed_) return std::nullopt;
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::yield();  // let the DDS threads (and anyone else) run on this core
    }
  }

  const std::size_t capacity_;
  WaitMode wait_mode_ = WaitMode::Block;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
  std::uint64_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace cort::dds
