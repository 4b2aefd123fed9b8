#pragma once
// Rectangular linear assignment behind one small interface, so that the per-class solver and the
// monolithic baseline differ only in which solver they hold.

#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include "cort/cost_matrix.hpp"

namespace cort {

struct Assignment {
  // (row, col) pairs, sorted by row.
  std::vector<std::pair<int, int>> matches;
  std::vector<int> unmatched_rows;  // ascending
  std::vector<int> unmatched_cols;  // ascending
  double total_cost = 0.0;          // sum of cost(row, col) over `matches`
};

class AssignmentSolver {
 public:
  virtual ~AssignmentSolver() = default;

  // Matches rows to columns. A pair is admissible only when its cost is strictly below
  // `max_cost`; pass +infinity for no gate. Throws std::invalid_argument on a NaN or infinite
  // cost, or a NaN `max_cost`. Solvers keep scratch buffers between calls, so one instance must
  // not be shared by threads.
  virtual Assignment solve(const CostMatrix& cost, double max_cost) = 0;
  virtual std::string_view name() const = 0;
};

// Which solver a solver unit uses (configuration key `assignment.solver`).
enum class SolverKind { JonkerVolgenant, Hungarian };

// `dummy_margin` is the paper's k in V = max + k; only the Hungarian solver uses it.
std::unique_ptr<AssignmentSolver> makeAssignmentSolver(SolverKind kind, double dummy_margin = 1.0);

}  // namespace cort
