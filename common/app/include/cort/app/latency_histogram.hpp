#pragma once
// LatencyHistogram: percentiles of a latency stream in fixed memory.
//
// Log-spaced buckets, 1 % wide, from 0.1 µs to about 10 s: a service or recorder that runs for
// days keeps the same 15 KB, and every percentile is within 1 % of the exact one (it reports the
// bucket's upper edge, capped at the largest value seen). Values are in microseconds; negative,
// NaN and infinite ones count as 0.

#include <array>
#include <cstdint>

namespace cort::app {

class LatencyHistogram {
 public:
  void add(double us);
  std::uint64_t count() const { return count_; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  double max() const { return max_; }
  // p in [0, 100]; 0 for an empty histogram.
  double percentile(double p) const;
  void clear() { *this = LatencyHistogram(); }

 private:
  static constexpr int kBuckets = 1900;
  std::array<std::uint64_t, kBuckets> buckets_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double max_ = 0.0;
};

}  // namespace cort::app
