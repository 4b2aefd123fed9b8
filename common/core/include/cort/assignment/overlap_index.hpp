#pragma once
// A uniform grid over a set of boxes that answers "which of them overlap this box with positive
// area": the spatial index behind the sparse stage 1 (sparse_assignment.hpp).
//
// Every stage-1 metric satisfies s <= IoU, so with cost 1 - s and a gate max_cost <= 1 a pair is
// admissible only when its boxes overlap with positive area; those are the only pairs the sparse
// path scores. The grid has about one cell per box, sized by the boxes' mean extent; a box is
// listed in every cell its closed extent touches, and a query visits the cells its own extent
// touches, so any strictly overlapping pair shares a cell (both map a point of their
// intersection to the same cell). A pair is reported only from the cell that holds its
// intersection's lower corner, which makes each report unique without marking boxes seen.
// A grid rather than a sort-and-sweep on x: at 1242x375 with
// hundreds of boxes nearly every box overlaps every other in x, and a sweep then tests all pairs.

#include <vector>

#include "cort/geometry/box.hpp"

namespace cort {

class OverlapIndex {
 public:
  // Indexes `boxes` (copied). Boxes with a NaN corner or a
  // negative extent overlap nothing and are not indexed.
  void build(const std::vector<Box>& boxes);

  // Appends to `out` the indices of the indexed boxes that overlap `query` with positive area
  // (min(x2) > max(x1) and min(y2) > max(y1)), each once, in an order that depends on the boxes
  // only (not ascending: callers sort what they keep).
  void query(const Box& query, std::vector<int>& out) const;

 private:
  int cellX(double x) const;
  int cellY(double y) const;

  double x0_ = 0.0, y0_ = 0.0, inv_w_ = 0.0, inv_h_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_;  // CSR: cell k holds entries_[cell_start_[k] .. cell_start_[k + 1])
  struct Entry {
    Box box;  // a copy: a query scans its cells' entries contiguously
    int index = 0;
  };
  std::vector<Entry> entries_;  // ascending index within a cell
};

// Whether a and b overlap with positive area.
inline bool overlapsWithArea(const Box& a, const Box& b) {
  return (a.x2 < b.x2 ? a.x2 : b.x2) > (a.x1 > b.x1 ? a.x1 : b.x1) &&
         (a.y2 < b.y2 ? a.y2 : b.y2) > (a.y1 > b.y1 ? a.y1 : b.y1);
}

}  // namespace cort
