#include "cort/app/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using cort::app::LatencyHistogram;

TEST(LatencyHistogram, EmptyReportsZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(50), 0.0);
  EXPECT_EQ(h.mean(), 0.0);
  EXPECT_EQ(h.max(), 0.0);
}

TEST(LatencyHistogram, PercentilesWithinOnePercentOfTheExactOnes) {
  // Log-normal latencies from 10 µs to tens of ms, as a DDS pipeline produces.
  std::mt19937 rng(3);
  std::lognormal_distribution<double> dist(std::log(500.0), 1.0);
  std::vector<double> values;
  LatencyHistogram h;
  for (int i = 0; i < 20000; ++i) {
    values.push_back(dist(rng));
    h.add(values.back());
  }
  std::sort(values.begin(), values.end());
  for (double p : {1.0, 50.0, 90.0, 99.0, 99.9}) {
    // The exact nearest-rank percentile.
    const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(values.size())));
    const double exact = values[rank - 1];
    EXPECT_GE(h.percentile(p), exact * 0.999) << "p" << p;
    EXPECT_LE(h.percentile(p), exact * 1.0101) << "p" << p;
  }
  EXPECT_DOUBLE_EQ(h.percentile(100), values.back());
  EXPECT_DOUBLE_EQ(h.max(), values.back());
  EXPECT_EQ(h.count(), values.size());
}

TEST(LatencyHistogram, KnownSmallSet) {
  LatencyHistogram h;
  for (double v : {100.0, 200.0, 300.0, 400.0}) h.add(v);
  EXPECT_DOUBLE_EQ(h.mean(), 250.0);
  EXPECT_NEAR(h.percentile(50), 200.0, 2.0);   // nearest rank: the 2nd of 4
  EXPECT_NEAR(h.percentile(75), 300.0, 3.0);
  EXPECT_DOUBLE_EQ(h.percentile(100), 400.0);  // capped at the largest value seen
}

TEST(LatencyHistogram, BadValuesCountAsZeroAndHugeOnesLandInTheLastBucket) {
  LatencyHistogram h;
  h.add(std::nan(""));
  h.add(-5.0);
  h.add(1e12);  // 11 days, beyond the last bucket edge
  EXPECT_EQ(h.count(), 3u);
  EXPECT_LE(h.percentile(50), 0.1);
  EXPECT_DOUBLE_EQ(h.max(), 1e12);
  EXPECT_GT(h.percentile(100), 1e6);
}

TEST(LatencyHistogram, FixedSize) {
  // The point of the class: memory does not depend on how many values were added.
  static_assert(sizeof(LatencyHistogram) < 16 * 1024);
  LatencyHistogram h;
  for (int i = 0; i < 100000; ++i) h.add(i % 977);
  EXPECT_EQ(h.count(), 100000u);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
}

}  // namespace
