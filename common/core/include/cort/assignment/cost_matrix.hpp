#pragma once
// The association cost matrix: one row per track, one column per detection.

#include <vector>

#include <Eigen/Core>

#include "cort/geometry/box.hpp"
#include "cort/geometry/box_similarity.hpp"

namespace cort {

// Row-major so that building it track by track writes contiguous memory.
using CostMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Throws std::invalid_argument naming the first NaN or infinite entry ("cost(2, 3) is NaN").
// Solvers call this: a non-finite cost is always an upstream bug, never a way to forbid a pair
// (use the algorithm's max_cost gate for that).
void requireFiniteCosts(const CostMatrix& cost);

// Stage-1 costs: cost(i, j) = 1 - similarity(metric, rows[i], cols[j]), resizing `cost`.
// For CIoU each box's aspect angle is computed once, not once per pair.
void fillBoxCosts(BoxMetric metric, const std::vector<Box>& rows, const std::vector<Box>& cols,
                  CostMatrix& cost);

}  // namespace cort
