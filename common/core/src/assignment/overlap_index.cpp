#include "cort/assignment/overlap_index.hpp"

#include <algorithm>
#include <cmath>

namespace cort {

namespace {
bool indexable(const Box& b) { return b.x1 <= b.x2 && b.y1 <= b.y2; }  // false for NaN too
}  // namespace

void OverlapIndex::build(const std::vector<Box>& boxes) {
  sorted_.clear();
  long_.clear();
  max_length_ = 0.0;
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
  if (n == 0) return;
  // Sweep along the axis that holds more box lengths: fewer boxes share a stretch of it.
  along_x_ = (x1 - x0) * sum_h >= (y1 - y0) * sum_w;
  const auto start = [&](const Box& b) { return along_x_ ? b.x1 : b.y1; };
  const auto length = [&](const Box& b) { return along_x_ ? b.width() : b.height(); };
  lengths_.clear();
  for (const Box& b : boxes)
    if (indexable(b)) lengths_.push_back(length(b));
  const auto middle = lengths_.begin() + static_cast<std::ptrdiff_t>(lengths_.size() / 2);
  std::nth_element(lengths_.begin(), middle, lengths_.end());
  const double long_length = 4.0 * *middle;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    if (!indexable(b)) continue;
    const Entry e{start(b), b, static_cast<int>(i)};
    if (length(b) > long_length) {
      long_.push_back(e);
    } else {
      sorted_.push_back(e);
      max_length_ = std::max(max_length_, length(b));
    }
  }
  std::sort(sorted_.begin(), sorted_.end(), [](const Entry& a, const Entry& b) {
    return a.start < b.start || (a.start == b.start && a.index < b.index);
  });
}

void OverlapIndex::query(const Box& q, std::vector<int>& out) const {
  if ((sorted_.empty() && long_.empty()) || !indexable(q)) return;
  const double lo = along_x_ ? q.x1 : q.y1, hi = along_x_ ? q.x2 : q.y2;
  // An entry starting at or before lo - max_length_ ends at or before lo (the pad covers the
  // rounding of lengths and of the subtraction); one starting at or after hi begins past the
  // query's end: neither overlaps.
  const double reach = max_length_ + 1e-12 * (std::fabs(lo) + max_length_);
  const auto first = std::partition_point(sorted_.begin(), sorted_.end(),
                                          [&](const Entry& e) { return e.start < lo - reach; });
  for (auto it = first; it != sorted_.end() && it->start < hi; ++it)
    if (overlapsWithArea(q, it->box)) out.push_back(it->index);
  for (const Entry& e : long_)
    if (overlapsWithArea(q, e.box)) out.push_back(e.index);
}

}  // namespace cort
