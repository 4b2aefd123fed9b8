#include "cort/metrics/box_similarity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cort::metrics {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

double intersection(const Box& a, const Box& b) {
  // np.maximum(min_[..., 2] - max_[..., 0], 0) * np.maximum(min_[..., 3] - max_[..., 1], 0)
  const double w = std::max(std::min(a.x2, b.x2) - std::max(a.x1, b.x1), 0.0);
  const double h = std::max(std::min(a.y2, b.y2) - std::max(a.y1, b.y1), 0.0);
  return w * h;
}

// (x1 - x0) * (y1 - y0) without clamping: an inverted box has a negative area, as in numpy.
double signedArea(const Box& b) { return (b.x2 - b.x1) * (b.y2 - b.y1); }

double iouGivenAreas(const Box& a, const Box& b, double area_a, double area_b) {
  double inter = intersection(a, b);
  double uni = area_a + area_b - inter;
  if (area_a <= 0 + kEps || area_b <= 0 + kEps || uni <= 0 + kEps) inter = 0.0;
  if (uni <= 0 + kEps) uni = 1.0;
  const double iou = inter / uni;
  // Only coordinates near the double range (|x| ~ 1e308) overflow into inf - inf = NaN here;
  // numpy would hand TrackEval a NaN that scipy then rejects. Such boxes overlap nothing.
  return std::isfinite(iou) ? iou : 0.0;
}

std::vector<double> areas(const std::vector<Box>& boxes) {
  std::vector<double> out;
  out.reserve(boxes.size());
  for (const Box& b : boxes) out.push_back(signedArea(b));
  return out;
}

}  // namespace

double boxIou(const Box& a, const Box& b) { return iouGivenAreas(a, b, signedArea(a), signedArea(b)); }

Eigen::MatrixXd boxIou(const std::vector<Box>& rows, const std::vector<Box>& cols) {
  const std::vector<double> row_areas = areas(rows);
  const std::vector<double> col_areas = areas(cols);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          iouGivenAreas(rows[i], cols[j], row_areas[i], col_areas[j]);
    }
  }
  return out;
}

double boxIoa(const Box& a, const Box& b) {
  const double area_a = signedArea(a);
  if (!(area_a > 0 + kEps)) return 0.0;
  const double ioa = intersection(a, b) / area_a;
  return std::isfinite(ioa) ? ioa : 0.0;  // see iouGivenAreas
}

Eigen::MatrixXd boxIoa(const std::vector<Box>& rows, const std::vector<Box>& cols) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = boxIoa(rows[i], cols[j]);
    }
  }
  return out;
}

}  // namespace cort::metrics
