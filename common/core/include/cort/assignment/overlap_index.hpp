#pragma once
// Which of a set of boxes overlap a given box with positive area: the spatial index behind the
// sparse stages (sparse_assignment.hpp).
//
// Every stage-1 metric satisfies s <= IoU, so with cost 1 - s and a gate max_cost <= 1 a pair is
// admissible only when its boxes overlap with positive area; those are the only pairs the sparse
// path scores. Sort and sweep on one axis: the boxes sorted by their start on the axis along
// which the scene is longest in box lengths; a query scans those starting less than one box
// length before it and before its end. Boxes much longer than the typical one (over 4 times the
// median) sit in a short list every query scans, so that one huge box does not widen every scan.
// Chosen over a uniform grid of box-sized cells (which lists each box in every cell it touches,
// so a query visits each neighbour several times): one frame's 438 queries of one class took
// 0.27 ms against 1.65 ms at 1242x375 (47 overlaps per query) and 8 us against 12-16 us at
// 15360x8640 (1 overlap per query), on cort-synth scenes of 20 classes x 500 objects.

#include <vector>

#include "cort/geometry/box.hpp"

namespace cort {

class OverlapIndex {
 public:
  // Indexes `boxes` (copied). Boxes with a NaN corner or a negative extent overlap nothing and
  // are not indexed.
  void build(const std::vector<Box>& boxes);

  // Appends to `out` the indices of the indexed boxes that overlap `query` with positive area
  // (min(x2) > max(x1) and min(y2) > max(y1)), each once, in an order that depends on the boxes
  // only (not ascending: callers sort what they keep).
  void query(const Box& query, std::vector<int>& out) const;

 private:
  struct Entry {
    double start = 0.0;  // on the sweep axis
    Box box;             // a copy: a query scans its entries contiguously
    int index = 0;
  };
  bool along_x_ = true;
  double max_length_ = 0.0;      // of the sorted entries, on the sweep axis
  std::vector<Entry> sorted_;    // by start, then index
  std::vector<Entry> long_;      // longer than 4 x the median length, by index
  std::vector<double> lengths_;  // scratch
};

// Whether a and b overlap with positive area.
inline bool overlapsWithArea(const Box& a, const Box& b) {
  return (a.x2 < b.x2 ? a.x2 : b.x2) > (a.x1 > b.x1 ? a.x1 : b.x1) &&
         (a.y2 < b.y2 ? a.y2 : b.y2) > (a.y1 > b.y1 ? a.y1 : b.y1);
}

}  // namespace cort
