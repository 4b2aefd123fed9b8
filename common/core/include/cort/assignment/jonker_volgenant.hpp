#pragma once
// Exact rectangular linear assignment (Jonker–Volgenant shortest augmenting paths) with a gate.

#include <vector>

#include "cort/assignment/assignment_algorithm.hpp"

namespace cort {

// Finds the matching M minimising sum over M of (cost(i, j) - max_cost) among admissible pairs
// (cost < max_cost): the optimal gated partial matching. Without a gate (max_cost = +inf) it is
// the optimal assignment of every row (or every column, whichever side is smaller).
// O(n^2 m) for an n x m matrix with n <= m.
class JonkerVolgenantAssignment final : public AssignmentAlgorithm {
 public:
  Assignment solve(const CostMatrix& cost, double max_cost) override;
  std::string_view name() const override { return "jonker-volgenant"; }

 private:
  // Complete assignment of every row of the row-major nr x nc matrix `c` (nr <= nc); leaves the
  // result in col4row_ / row4col_.
  void solveRectangular(const double* c, int nr, int nc);
  // One Dijkstra search from `row` over reduced costs; returns the free column it reaches and
  // the path length in `min_val`.
  int augmentingPath(const double* c, int nr, int nc, int row, double& min_val);

  // Scratch reused across calls so that the per-frame path does not allocate once warmed up.
  std::vector<double> u_, v_, shortest_;
  std::vector<int> path_, row4col_, col4row_, remaining_;
  std::vector<char> sr_, sc_;
  // Transposed and/or gated costs. A vector rather than a CostMatrix: Eigen reallocates on every
  // size change, a vector keeps its capacity when the next frame is smaller.
  std::vector<double> work_;
};

}  // namespace cort
