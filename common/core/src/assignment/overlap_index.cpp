#include "cort/assignment/overlap_index.hpp"

#include <algorithm>
#include <cmath>

namespace cort {

namespace {
bool indexable(const Box& b) { return b.x1 <= b.x2 && b.y1 <= b.y2; }  // false for NaN too
}  // namespace

int OverlapIndex::cellX(double x) const {
  const double c = std::floor((x - x0_) * inv_w_);
  return c <= 0.0 ? 0 : (c >= nx_ - 1 ? nx_ - 1 : static_cast<int>(c));
}

int OverlapIndex::cellY(double y) const {
  const double c = std::floor((y - y0_) * inv_h_);
  return c <= 0.0 ? 0 : (c >= ny_ - 1 ? ny_ - 1 : static_cast<int>(c));
}

void OverlapIndex::build(const std::vector<Box>& boxes) {
  entries_.clear();
  nx_ = ny_ = 0;
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0, sum_w = 0.0, sum_h = 0.0;
  int n = 0;
  for (const Box& b : boxes) {
    if (!indexable(b)) continue;
    if (n == 0) {
      x0 = b.x1, y0 = b.y1, x1 = b.x2, y1 = b.y2;
    } else {
      x0 = std::min(x0, b.x1), y0 = std::min(y0, b.y1), x1 = std::max(x1, b.x2), y1 = std::max(y1, b.y2);
    }
    sum_w += b.width();
    sum_h += b.height();
    ++n;
  }
  cell_start_.assign(1, 0);
  if (n == 0) return;
  // Cells of the mean box size, at most about 2 sqrt(n) a side so that the grid stays O(n) cells.
  const double extent_w = x1 - x0, extent_h = y1 - y0;
  const int max_side = 2 * static_cast<int>(std::sqrt(static_cast<double>(n))) + 1;
  const auto side = [&](double extent, double mean) {
    if (!(extent > 0.0) || !(mean > 0.0)) return 1;
    const double cells = std::ceil(extent / mean);
    return cells >= max_side ? max_side : std::max(1, static_cast<int>(cells));
  };
  nx_ = side(extent_w, sum_w / n);
  ny_ = side(extent_h, sum_h / n);
  x0_ = x0, y0_ = y0;
  inv_w_ = extent_w > 0.0 ? nx_ / extent_w : 0.0;
  inv_h_ = extent_h > 0.0 ? ny_ / extent_h : 0.0;

  // Counting sort into cells; boxes in ascending index, so each cell's list is ascending.
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cell_start_.assign(cells + 1, 0);
  for (const Box& b : boxes) {
    if (!indexable(b)) continue;
    const int ax = cellX(b.x1), bx = cellX(b.x2), ay = cellY(b.y1), by = cellY(b.y2);
    for (int cy = ay; cy <= by; ++cy)
      for (int cx = ax; cx <= bx; ++cx) ++cell_start_[static_cast<std::size_t>(cy) * nx_ + cx + 1];
  }
  for (std::size_t k = 0; k < cells; ++k) cell_start_[k + 1] += cell_start_[k];
  entries_.resize(static_cast<std::size_t>(cell_start_[cells]));
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    if (!indexable(b)) continue;
    const int ax = cellX(b.x1), bx = cellX(b.x2), ay = cellY(b.y1), by = cellY(b.y2);
    for (int cy = ay; cy <= by; ++cy)
      for (int cx = ax; cx <= bx; ++cx)
        entries_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cy) * nx_ + cx]++)] = {b, static_cast<int>(i)};
  }
}

void OverlapIndex::query(const Box& q, std::vector<int>& out) const {
  if (nx_ == 0 || !indexable(q)) return;
  const int ax = cellX(q.x1), bx = cellX(q.x2), ay = cellY(q.y1), by = cellY(q.y2);
  for (int cy = ay; cy <= by; ++cy) {
    for (int cx = ax; cx <= bx; ++cx) {
      const std::size_t k = static_cast<std::size_t>(cy) * nx_ + cx;
      for (int e = cell_start_[k]; e < cell_start_[k + 1]; ++e) {
        const Entry& entry = entries_[static_cast<std::size_t>(e)];
        const Box& b = entry.box;
        if (!overlapsWithArea(q, b)) continue;
        // Both boxes are listed in the cell of their intersection's lower corner: report it there only.
        if (cellX(q.x1 > b.x1 ? q.x1 : b.x1) == cx && cellY(q.y1 > b.y1 ? q.y1 : b.y1) == cy) out.push_back(entry.index);
      }
    }
  }
}

}  // namespace cort
