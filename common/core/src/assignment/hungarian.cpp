// Kuhn–Munkres with row/column potentials, O(n^3) on the padded square matrix: each real or dummy
// row is inserted in turn and reaches a free column along a shortest alternating path.

#include "cort/assignment/hungarian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cort {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

HungarianAssignment::HungarianAssignment(double dummy_margin) : dummy_margin_(dummy_margin) {
  if (!std::isfinite(dummy_margin) || dummy_margin <= 0.0) {
    throw std::invalid_argument("Hungarian dummy_margin must be finite and > 0, got " +
                                std::to_string(dummy_margin));
  }
}

Assignment HungarianAssignment::solve(const CostMatrix& cost, double max_cost) {
  requireFiniteCosts(cost);
  if (std::isnan(max_cost)) throw std::invalid_argument("max_cost is NaN");

  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  const bool solvable = rows > 0 && cols > 0;

  if (solvable) {
    const int n = std::max(rows, cols);
    // The paper's V = max + k: every dummy pair is worse than every real one.
    const double dummy = cost.maxCoeff() + dummy_margin_;
    padded_.resize(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
    auto out_row = padded_.begin();
    for (int i = 0; i < n; ++i, out_row += n) {
      if (i < rows) {
        std::copy(cost.row(i).data(), cost.row(i).data() + cols, out_row);
        std::fill(out_row + cols, out_row + n, dummy);
      } else {
        std::fill(out_row, out_row + n, dummy);
      }
    }
    solveSquare(n);
  }

  // Assign first, gate after: a real pair at or above the gate is dropped rather than traded for
  // a worse but admissible one, as in DeepSORT's matching step.
  Assignment out;
  out.matches.reserve(static_cast<std::size_t>(std::min(rows, cols)));
  std::vector<char>& col_matched = used_;  // solveSquare is done with it
  col_matched.assign(static_cast<std::size_t>(cols), 0);
  for (int r = 0; r < rows; ++r) {
    const int c = solvable ? col4row_[r] : -1;
    if (c >= 0 && c < cols && cost(r, c) < max_cost) {
      out.matches.emplace_back(r, c);
      out.total_cost += cost(r, c);
      col_matched[c] = 1;
    } else {
      out.unmatched_rows.push_back(r);
    }
  }
  for (int c = 0; c < cols; ++c) {
    if (!col_matched[c]) out.unmatched_cols.push_back(c);
  }
  return out;
}

void HungarianAssignment::solveSquare(int n) {
  // 1-based columns with column 0 as the virtual start of every search (p_[0] is the row being
  // inserted); rows are 1-based in p_ and u_ as well.
  const std::size_t size = static_cast<std::size_t>(n) + 1;
  u_.assign(size, 0.0);
  v_.assign(size, 0.0);
  p_.assign(size, 0);
  way_.assign(size, 0);
  minv_.resize(size);
  used_.resize(size);

  for (int i = 1; i <= n; ++i) {
    p_[0] = i;
    int j0 = 0;
    std::fill(minv_.begin(), minv_.end(), kInf);
    std::fill(used_.begin(), used_.end(), 0);
    do {
      used_[j0] = 1;
      const int i0 = p_[j0];
      const double* row = padded_.data() + static_cast<std::size_t>(i0 - 1) * n;
      const double ui0 = u_[i0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used_[j]) continue;
        const double cur = row[j - 1] - ui0 - v_[j];
        if (cur < minv_[j]) {
          minv_[j] = cur;
          way_[j] = j0;
        }
        if (minv_[j] < delta) {
          delta = minv_[j];
          j1 = j;
        }
      }
      // Only reachable when finite costs overflowed in the potentials; without it the search
      // would never terminate.
      if (j1 == 0) throw std::overflow_error("assignment costs are too large to solve");
      for (int j = 0; j <= n; ++j) {
        if (used_[j]) {
          u_[p_[j]] += delta;
          v_[j] -= delta;
        } else {
          minv_[j] -= delta;
        }
      }
      j0 = j1;
    } while (p_[j0] != 0);
    do {
      const int j1 = way_[j0];
      p_[j0] = p_[j1];
      j0 = j1;
    } while (j0 != 0);
  }

  col4row_.resize(static_cast<std::size_t>(n));
  for (int j = 1; j <= n; ++j) col4row_[p_[j] - 1] = j - 1;
}

}  // namespace cort
