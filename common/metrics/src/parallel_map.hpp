#pragma once
// Internal: runs independent per-sequence work on a few threads. Results are stored by index, so
// the output (and every sum made from it afterwards, in index order) does not depend on the
// number of threads or on scheduling.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace cort::metrics::detail {

// out[i] = work(i) for i in [0, n), on min(threads, n) threads (threads <= 0: one per core).
// If any call throws, the exception of the lowest failing index is rethrown after all threads
// have stopped, so the error reported is the same as a sequential run would report.
template <typename Result, typename Work>
std::vector<Result> parallelMap(std::size_t n, int threads, Work work) {
  std::vector<Result> out(n);
  std::vector<std::exception_ptr> errors(n);
  std::size_t num_threads = threads > 0 ? static_cast<std::size_t>(threads)
                                        : std::max(1u, std::thread::hardware_concurrency());
  num_threads = std::min(num_threads, n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto worker = [&] {
    for (std::size_t i = next++; i < n && !failed; i = next++) {
      try {
        out[i] = work(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  if (num_threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(num_threads - 1);
    for (std::size_t t = 1; t < num_threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& thread : pool) thread.join();
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return out;
}

}  // namespace cort::metrics::detail
