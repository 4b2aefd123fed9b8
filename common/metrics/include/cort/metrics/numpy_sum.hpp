#pragma once
// Floating-point sums in the order numpy performs them, so that figures TrackEval derives with
// np.sum / np.mean / ndarray.sum(axis) come out bit-for-bit the same here, not merely close.
//
// numpy reduces a contiguous run of doubles with pairwise summation (numpy/core/src/umath/
// loops_utils.h.src, pairwise_sum): fewer than 8 values are added left to right, up to 128 are
// added in 8 interleaved partial sums combined as ((r0+r1)+(r2+r3))+((r4+r5)+(r6+r7)), and
// longer runs are split in two halves (the first a multiple of 8 long) summed recursively.

#include <cstddef>
#include <vector>

namespace cort::metrics {

// numpy's pairwise sum of n doubles starting at `values`, `stride` doubles apart.
double numpyPairwiseSum(const double* values, std::size_t n, std::size_t stride = 1);

// np.mean of a 1-D array: the pairwise sum divided by the count. NaN for no values, like
// np.mean([]) (which also warns).
double numpyMean(const double* values, std::size_t n);
inline double numpyMean(const std::vector<double>& values) {
  return numpyMean(values.data(), values.size());
}

}  // namespace cort::metrics
