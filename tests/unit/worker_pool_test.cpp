#include "cort/tracker/worker_pool.hpp"

#include <atomic>
#include <string>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace cort {
namespace {

TEST(WorkerPool, RunsEveryTaskExactlyOncePerBatch) {
  for (int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    std::vector<std::atomic<int>> counts(7);
    for (int batch = 0; batch < 2000; ++batch) {
      pool.run(7, [&](int i) { counts[static_cast<std::size_t>(i)].fetch_add(1); });
    }
    for (auto& c : counts) EXPECT_EQ(c.load(), 2000) << threads << " threads";
  }
}

TEST(WorkerPool, BatchesOfVaryingSizeDoNotBleedIntoEachOther) {
  WorkerPool pool(3);
  for (int batch = 1; batch < 500; ++batch) {
    const int n = batch % 9;
    std::vector<int> hit(static_cast<std::size_t>(n), 0);
    pool.run(n, [&](int i) { hit[static_cast<std::size_t>(i)] += 1; });
    for (int h : hit) ASSERT_EQ(h, 1) << "batch " << batch;
  }
}

TEST(WorkerPool, RethrowsATaskException) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run(4, [](int i) { if (i == 2) throw std::runtime_error("task 2"); }), std::runtime_error);
  int ran = 0;
  pool.run(1, [&](int) { ++ran; });  // still usable
  EXPECT_EQ(ran, 1);
}

TEST(WorkerPool, NestedBatchesRunEveryTaskOnceWithoutDeadlock) {
  for (int threads : {1, 2, 8}) {
    WorkerPool pool(threads);
    std::vector<std::atomic<int>> counts(6 * 5);
    for (int batch = 0; batch < 200; ++batch) {
      pool.run(6, [&](int outer) {
        pool.run(5, [&](int inner) { counts[static_cast<std::size_t>(outer * 5 + inner)].fetch_add(1); });
      });
    }
    for (auto& c : counts) EXPECT_EQ(c.load(), 200) << threads << " threads";
  }
}

TEST(WorkerPool, ABatchOfOneTaskLeavesThePoolToTheBatchItStarts) {
  WorkerPool pool(2);
  std::atomic<int> other_threads{0};
  const auto caller = std::this_thread::get_id();
  // The single task runs on the caller but not as a task: its own batch may use the worker (and,
  // with 2 tasks spinning until both started, must: the caller alone could not start both).
  pool.run(1, [&](int) {
    std::atomic<int> started{0};
    pool.run(2, [&](int) {
      started.fetch_add(1);
      // Bounded, so that a pool that ran the batch inline fails the test instead of hanging it.
      for (long k = 0; started.load() < 2 && k < 100'000'000; ++k) std::this_thread::yield();
      if (std::this_thread::get_id() != caller) other_threads.fetch_add(1);
    });
  });
  EXPECT_EQ(other_threads.load(), 1);
}

TEST(WorkerPool, ANestedBatchTakesAnIdleWorker) {
  // Outer task 1 ends at once; outer task 0's nested batch of 2 tasks spins until both started,
  // which needs the worker that finished task 1 (the caller alone could not start both).
  for (int round = 0; round < 20; ++round) {
    WorkerPool pool(2);
    std::atomic<int> both{0};
    pool.run(2, [&](int outer) {
      if (outer != 0) return;
      std::atomic<int> started{0};
      pool.run(2, [&](int) {
        started.fetch_add(1);
        for (long k = 0; started.load() < 2 && k < 100'000'000; ++k) std::this_thread::yield();
        if (started.load() == 2) both.fetch_add(1);
      });
    });
    EXPECT_EQ(both.load(), 2) << "round " << round;
  }
}

TEST(WorkerPool, DeeplyNestedBatchesOnManyThreadsRunEveryTaskOnce) {
  for (int threads : {2, 3, 8}) {
    WorkerPool pool(threads);
    std::vector<std::atomic<int>> counts(4 * 3 * 5);
    for (int batch = 0; batch < 100; ++batch) {
      pool.run(4, [&](int a) {
        pool.run(3, [&](int b) {
          pool.run(5, [&](int c) { counts[static_cast<std::size_t>((a * 3 + b) * 5 + c)].fetch_add(1); });
        });
      });
    }
    for (auto& c : counts) EXPECT_EQ(c.load(), 100) << threads << " threads";
  }
}

TEST(WorkerPool, BatchesFromSeveralThreadsAtOnceEachRunCompletely) {
  WorkerPool pool(3);
  std::vector<std::thread> callers;
  std::vector<std::vector<int>> hits(4, std::vector<int>(7 * 300, 0));
  for (std::size_t c = 0; c < hits.size(); ++c) {
    callers.emplace_back([&, c] {
      for (int batch = 0; batch < 300; ++batch)
        pool.run(7, [&](int i) { hits[c][static_cast<std::size_t>(batch * 7 + i)] += 1; });
    });
  }
  for (auto& t : callers) t.join();
  for (const auto& h : hits)
    for (int n : h) ASSERT_EQ(n, 1);
}

TEST(WorkerPool, InlineBatchesRunEveryTaskAndRethrowTheFirstException) {
  WorkerPool pool(1);
  int ran = 0;
  try {
    pool.run(4, [&](int i) {
      ++ran;
      if (i >= 1) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 1");
  }
  EXPECT_EQ(ran, 4);
}

TEST(WorkerPool, ZeroMeansOnePerCore) { EXPECT_GE(resolveThreadCount(0), 1); }

}  // namespace
}  // namespace cort
