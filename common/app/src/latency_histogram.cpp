#include "cort/app/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace cort::app {

namespace {
constexpr double kMinUs = 0.1;
constexpr double kGrowth = 1.01;
}  // namespace

void LatencyHistogram::add(double us) {
  if (!std::isfinite(us) || us < 0.0) us = 0.0;
  int b = 0;
  if (us > kMinUs) b = static_cast<int>(std::ceil(std::log(us / kMinUs) / std::log(kGrowth)));
  b = std::clamp(b, 0, kBuckets - 1);
  ++buckets_[static_cast<std::size_t>(b)];
  ++count_;
  sum_ += us;
  max_ = std::max(max_, us);
}

double LatencyHistogram::percentile(double p) const {
  if (count_ == 0) return 0.0;
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += buckets_[static_cast<std::size_t>(b)];
    if (seen >= rank) return std::min(max_, kMinUs * std::pow(kGrowth, b));
  }
  return max_;
}

}  // namespace cort::app
