#pragma once
// Internal: scipy.optimize.linear_sum_assignment on top of the core's exact solver.

#include <utility>
#include <vector>

#include "cort/assignment/cost_matrix.hpp"
#include "cort/assignment/jonker_volgenant.hpp"

namespace cort::metrics::detail {

// scipy.optimize.linear_sum_assignment(cost): a complete minimum-cost assignment of
// min(rows, cols) pairs, sorted by row. JonkerVolgenantAssignment is the same shortest-augmenting-path
// algorithm scipy runs (Crouse 2016, including its tie-breaks and its transposition of tall
// matrices), and with an infinite max_cost it never leaves a pair out. TrackEval maximises by
// passing -score, and so do the callers here.
inline std::vector<std::pair<int, int>> linearSumAssignment(JonkerVolgenantAssignment& solver,
                                                            const CostMatrix& cost) {
  if (cost.rows() == 0 || cost.cols() == 0) return {};
  return solver.solve(cost, std::numeric_limits<double>::infinity()).matches;
}

}  // namespace cort::metrics::detail
