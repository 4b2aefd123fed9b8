#include "cort/metrics/numpy_sum.hpp"

#include <limits>

namespace cort::metrics {

namespace {
constexpr std::size_t kUnroll = 8;          // numpy's 8 interleaved partial sums
constexpr std::size_t kPairwiseBlock = 128;  // PW_BLOCKSIZE
}  // namespace

double numpyPairwiseSum(const double* values, std::size_t n, std::size_t stride) {
  if (n < kUnroll) {
    // numpy starts this loop from -0.0 (so that a sum of -0.0 stays -0.0); every value TrackEval
    // sums is a count or a similarity, and x + (-0.0) == x exactly, so the start is immaterial.
    double sum = -0.0;
    for (std::size_t i = 0; i < n; ++i) sum += values[i * stride];
    return sum;
  }
  if (n <= kPairwiseBlock) {
    double r[kUnroll];
    for (std::size_t j = 0; j < kUnroll; ++j) r[j] = values[j * stride];
    std::size_t i = kUnroll;
    for (; i < n - (n % kUnroll); i += kUnroll) {
      for (std::size_t j = 0; j < kUnroll; ++j) r[j] += values[(i + j) * stride];
    }
    double sum = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) sum += values[i * stride];
    return sum;
  }
  std::size_t half = n / 2;
  half -= half % kUnroll;
  return numpyPairwiseSum(values, half, stride) +
         numpyPairwiseSum(values + half * stride, n - half, stride);
}

double numpyMean(const double* values, std::size_t n) {
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return numpyPairwiseSum(values, n) / static_cast<double>(n);
}

}  // namespace cort::metrics
