#include "cort/tracker/worker_pool.hpp"

#include <atomic>
#include <stdexcept>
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

TEST(WorkerPool, ZeroMeansOnePerCore) { EXPECT_GE(resolveThreadCount(0), 1); }

}  // namespace
}  // namespace cort
