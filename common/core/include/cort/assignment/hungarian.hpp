#pragma once
// Classical Hungarian (Kuhn–Munkres) on a square matrix, padded as in the CORT paper: the n x n
// problem, n = max(rows, cols), is filled with the dummy value V = max(cost) + k. This is the
// monolithic DeepSORT-style baseline; it pays for the padding, which is the point of comparing.

#include <vector>

#include "cort/assignment/assignment_algorithm.hpp"

namespace cort {

class HungarianAssignment final : public AssignmentAlgorithm {
 public:
  // `dummy_margin` is the paper's k (> 0).
  explicit HungarianAssignment(double dummy_margin = 1.0);

  // Solves the padded square problem optimally, then drops pairs that involve padding and pairs
  // whose cost is not below `max_cost` (assign first, gate after, as DeepSORT does).
  Assignment solve(const CostMatrix& cost, double max_cost) override;
  std::string_view name() const override { return "hungarian"; }

 private:
  // Kuhn–Munkres with potentials on the n x n padded_ matrix; leaves the result in col4row_.
  void solveSquare(int n);

  double dummy_margin_;
  // Row-major n x n; a vector so that its capacity survives smaller frames (see
  // JonkerVolgenantAssignment::work_).
  std::vector<double> padded_;
  std::vector<double> u_, v_, minv_;
  std::vector<int> p_, way_, col4row_;
  std::vector<char> used_;
};

}  // namespace cort
