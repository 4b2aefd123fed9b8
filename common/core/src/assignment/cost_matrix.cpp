#include "cort/assignment/cost_matrix.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cort {

void requireFiniteCosts(const CostMatrix& cost) {
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      const double c = cost(i, j);
      if (std::isfinite(c)) continue;
      throw std::invalid_argument("cost(" + std::to_string(i) + ", " + std::to_string(j) + ") is " +
                                  (std::isnan(c) ? "NaN" : "infinite"));
    }
  }
}

void fillBoxCosts(BoxMetric metric, const std::vector<Box>& rows, const std::vector<Box>& cols,
                  CostMatrix& cost) {
  const auto n = static_cast<Eigen::Index>(rows.size());
  const auto m = static_cast<Eigen::Index>(cols.size());
  cost.resize(n, m);
  if (metric != BoxMetric::Ciou) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < m; ++j) {
        cost(i, j) = 1.0 - similarity(metric, rows[static_cast<std::size_t>(i)], cols[static_cast<std::size_t>(j)]);
      }
    }
    return;
  }
  // One scratch buffer per thread (solvers run on pool threads): no allocation once warm.
  thread_local std::vector<double> col_angles;
  col_angles.resize(cols.size());
  for (std::size_t j = 0; j < cols.size(); ++j) col_angles[j] = aspectAngle(cols[j]);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Box& a = rows[static_cast<std::size_t>(i)];
    const double angle = aspectAngle(a);
    for (Eigen::Index j = 0; j < m; ++j) {
      cost(i, j) = 1.0 - ciou(a, cols[static_cast<std::size_t>(j)], angle, col_angles[static_cast<std::size_t>(j)]);
    }
  }
}

}  // namespace cort
