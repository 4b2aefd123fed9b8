#pragma once
// Exact gated assignment on a sparse set of admissible pairs, by connected components.
//
// The Jonker-Volgenant solver minimises sum over its matches of min(cost - max_cost, 0): pairs
// at or above the gate contribute nothing, so only admissible pairs (cost < max_cost) matter, and
// the objective is a sum over the connected components of the bipartite graph those pairs form.
// Solving each component on its own small dense matrix (its other cells inadmissible) and taking
// the union is therefore an optimal assignment of the whole. A component of one row and one
// column needs no solver. A large component whose pairs are a small part of its cells (crowded
// scenes, where one chain of overlaps spans hundreds of boxes) is solved on its pairs alone by the
// same shortest-augmenting-path method (Dijkstra over the pairs, with a private zero-cost "stay
// unmatched" column per row), which is exact too. The classical Hungarian (assign everything, gate after) does not
// decompose this way, so the callers keep it dense.
//
// Deterministic: components are numbered by their lowest row, each writes its own slot, and the
// matches come back sorted by row, whatever the executor and its thread count.

#include <utility>
#include <vector>

#include "cort/assignment/assignment_algorithm.hpp"
#include "cort/tracker/executor.hpp"

namespace cort {

struct GatedPair {
  int row = 0;
  int col = 0;
  double cost = 0.0;  // < the gate
};

class ComponentAssignment {
 public:
  // `pairs`: the admissible pairs of a rows x cols problem, sorted by (row, col), each once, every
  // cost finite and below `max_cost`. Returns what JonkerVolgenantAssignment::solve returns for
  // the dense matrix with those costs and every other cell at or above the gate (up to ties).
  // Components become tasks on `executor` (nullptr: all on the caller) when their summed work
  // reaches `parallel_min_cells` cells.
  Assignment solve(const std::vector<GatedPair>& pairs, int rows, int cols, double max_cost, Executor* executor,
                   int parallel_min_cells);

  // Components of the last solve() and the largest one's rows x cols (for statistics and tests).
  int components() const { return static_cast<int>(component_rows_.size()) - 1; }
  long long largestComponentCells() const { return largest_cells_; }

 private:
  int find(int node);
  void solveComponent(int k, double max_cost, const std::vector<GatedPair>& pairs);
  // The sparse shortest-augmenting-path solver for component k; writes its matches like the above.
  void solveSparseComponent(int k, double max_cost, const std::vector<GatedPair>& pairs);

  std::vector<int> parent_;             // union-find over rows (0 .. rows) and cols (rows ..)
  std::vector<int> component_of_root_;  // node -> component of the root, -1 for none yet
  std::vector<int> component_of_pair_;
  std::vector<int> local_row_, local_col_;   // index inside its component
  std::vector<int> component_rows_, component_cols_, component_pairs_;  // CSR starts, size n + 1
  std::vector<int> rows_, cols_, pair_index_;                            // CSR entries
  std::vector<int> match_start_, match_count_;
  std::vector<std::pair<int, int>> matches_;
  std::vector<char> matched_col_;
  std::vector<int> item_start_;  // components [item_start_[t], item_start_[t + 1]) are task t
  long long largest_cells_ = 0;
};

}  // namespace cort
