#pragma once
// Rectangular linear assignment behind one small interface, so that CORT's class solvers and the
// monolithic baseline differ only in which algorithm they hold.

#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include "cort/assignment/cost_matrix.hpp"

namespace cort {

struct Assignment {
  // (row, col) pairs, sorted by row.
  std::vector<std::pair<int, int>> matches;
  std::vector<int> unmatched_rows;  // ascending
  std::vector<int> unmatched_cols;  // ascending
  double total_cost = 0.0;          // sum of cost(row, col) over `matches`
};

class AssignmentAlgorithm {
 public:
  virtual ~AssignmentAlgorithm() = default;

  // Matches rows to columns. A pair is admissible only when its cost is strictly below
  // `max_cost`; pass +infinity for no gate. Throws std::invalid_argument on a NaN or infinite
  // cost, or a NaN `max_cost`. Solvers keep scratch buffers between calls, so one instance must
  // not be shared by threads.
  virtual Assignment solve(const CostMatrix& cost, double max_cost) = 0;
  virtual std::string_view name() const = 0;
};

// Which algorithm a class solver uses (configuration key `assignment.algorithm`).
enum class AssignmentKind { JonkerVolgenant, Hungarian };

// `dummy_margin` is the paper's k in V = max + k; only the Hungarian uses it.
std::unique_ptr<AssignmentAlgorithm> makeAssignmentAlgorithm(AssignmentKind kind, double dummy_margin = 1.0);

}  // namespace cort
