// Shortest augmenting paths after Crouse, "On implementing 2D rectangular assignment algorithms"
// (IEEE TAES 2016), the variant behind scipy.optimize.linear_sum_assignment: one Dijkstra search
// per row over reduced costs, with dual potentials that keep those reduced costs non-negative.

#include "cort/assignment/jonker_volgenant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace cort {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

Assignment JonkerVolgenantAssignment::solve(const CostMatrix& cost, double max_cost) {
  requireFiniteCosts(cost);
  if (std::isnan(max_cost)) throw std::invalid_argument("max_cost is NaN");

  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  // The search assigns every row of a matrix that is no taller than it is wide.
  const bool transposed = rows > cols;
  const int nr = transposed ? cols : rows;
  const int nc = transposed ? rows : cols;

  if (nr > 0) {
    // A gate above every entry admits every pair, and then the complete assignment already
    // minimises sum(cost - max_cost). Skipping the shifted costs in that case also keeps a huge
    // gate from swamping the costs' low bits.
    const bool gated = max_cost <= cost.maxCoeff();
    const double* c = cost.data();
    if (transposed || gated) {
      // Complete assignment on min(cost - max_cost, 0): an inadmissible pair costs the same as
      // leaving its row unmatched, so dropping those pairs afterwards leaves the optimal gated
      // partial matching.
      work_.resize(static_cast<std::size_t>(nr) * static_cast<std::size_t>(nc));
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
          double x = cost(i, j);
          if (gated) x = x < max_cost ? x - max_cost : 0.0;
          work_[transposed ? static_cast<std::size_t>(j) * nc + i
                           : static_cast<std::size_t>(i) * nc + j] = x;
        }
      }
      c = work_.data();
    }
    solveRectangular(c, nr, nc);
  }

  Assignment out;
  out.matches.reserve(static_cast<std::size_t>(nr));
  for (int r = 0; r < rows; ++r) {
    const int c = nr == 0 ? -1 : (transposed ? row4col_[r] : col4row_[r]);
    if (c >= 0 && cost(r, c) < max_cost) {
      out.matches.emplace_back(r, c);
      out.total_cost += cost(r, c);
    } else {
      out.unmatched_rows.push_back(r);
    }
  }
  for (int c = 0; c < cols; ++c) {
    const int r = nr == 0 ? -1 : (transposed ? col4row_[c] : row4col_[c]);
    if (r < 0 || !(cost(r, c) < max_cost)) out.unmatched_cols.push_back(c);
  }
  return out;
}

void JonkerVolgenantAssignment::solveRectangular(const double* c, int nr, int nc) {
  u_.assign(static_cast<std::size_t>(nr), 0.0);
  v_.assign(static_cast<std::size_t>(nc), 0.0);
  shortest_.resize(static_cast<std::size_t>(nc));
  path_.assign(static_cast<std::size_t>(nc), -1);
  col4row_.assign(static_cast<std::size_t>(nr), -1);
  row4col_.assign(static_cast<std::size_t>(nc), -1);
  sr_.resize(static_cast<std::size_t>(nr));
  sc_.resize(static_cast<std::size_t>(nc));
  remaining_.resize(static_cast<std::size_t>(nc));

  for (int cur = 0; cur < nr; ++cur) {
    double min_val = 0.0;
    const int sink = augmentingPath(c, nr, nc, cur, min_val);

    // Dual update: keeps every reduced cost non-negative and every matched pair's reduced cost
    // zero, which is what lets the next search use Dijkstra.
    u_[cur] += min_val;
    for (int i = 0; i < nr; ++i) {
      if (sr_[i] && i != cur) u_[i] += min_val - shortest_[col4row_[i]];
    }
    for (int j = 0; j < nc; ++j) {
      if (sc_[j]) v_[j] -= min_val - shortest_[j];
    }

    // Flip the alternating path back from the sink to `cur`.
    for (int j = sink;;) {
      const int i = path_[j];
      row4col_[j] = i;
      std::swap(col4row_[i], j);
      if (i == cur) break;
    }
  }
}

int JonkerVolgenantAssignment::augmentingPath(const double* c, int nr, int nc, int row,
                                          double& min_val) {
  // Columns not yet reached, in a fixed order so that ties resolve the same way on every call.
  int num_remaining = nc;
  for (int it = 0; it < nc; ++it) remaining_[it] = nc - it - 1;
  std::fill(sr_.begin(), sr_.begin() + nr, 0);
  std::fill(sc_.begin(), sc_.begin() + nc, 0);
  std::fill(shortest_.begin(), shortest_.begin() + nc, kInf);

  double lowest_so_far = 0.0;
  int i = row;
  for (;;) {
    sr_[i] = 1;
    const double* ci = c + static_cast<std::size_t>(i) * nc;
    const double base = lowest_so_far - u_[i];
    int index = -1;
    double lowest = kInf;
    for (int it = 0; it < num_remaining; ++it) {
      const int j = remaining_[it];
      const double r = base + ci[j] - v_[j];
      if (r < shortest_[j]) {
        path_[j] = i;
        shortest_[j] = r;
      }
      // Among equally short columns prefer a free one: the search ends sooner.
      if (shortest_[j] < lowest || (shortest_[j] == lowest && row4col_[j] == -1)) {
        lowest = shortest_[j];
        index = it;
      }
    }
    // Only reachable when finite costs overflowed in the potentials.
    if (index < 0 || !std::isfinite(lowest)) {
      throw std::overflow_error("assignment costs are too large to solve");
    }
    lowest_so_far = lowest;
    const int j = remaining_[index];
    sc_[j] = 1;
    remaining_[index] = remaining_[--num_remaining];
    if (row4col_[j] == -1) {
      min_val = lowest_so_far;
      return j;
    }
    i = row4col_[j];
  }
}

}  // namespace cort
