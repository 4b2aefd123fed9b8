#pragma once
// TrackEval's box overlaps (_BaseDataset._calculate_box_ious), computed with exactly its
// formulas so that degenerate boxes score as they do there. Boxes are corners (x0, y0, x1, y1);
// MOTChallenge (x, y, w, h) boxes become (x, y, x + w, y + h) first, as TrackEval converts them.
//
//   intersection = max(min(x1a, x1b) - max(x0a, x0b), 0) * max(min(y1a, y1b) - max(y0a, y0b), 0)
//   area         = (x1 - x0) * (y1 - y0)        (negative for an inverted box, as numpy gives)
//
// IoU: the intersection is zeroed when either area or the union is <= eps, and a union <= eps
// is replaced by 1, so an inverted (x1 < x0) or empty box has IoU 0 with everything.
// IoA (do_ioa=True): intersection / area of the first box, 0 when that area is <= eps.
// A result that overflows to NaN (coordinates near 1e308) is 0.
// eps is np.finfo('float').eps = 2^-52.

#include <vector>

#include <Eigen/Core>

#include "cort/geometry/box.hpp"

namespace cort::metrics {

// rows.size() x cols.size() matrix of IoUs.
Eigen::MatrixXd boxIou(const std::vector<Box>& rows, const std::vector<Box>& cols);
double boxIou(const Box& a, const Box& b);

// rows.size() x cols.size() matrix of intersection over the area of the row box (used for
// "fraction of a tracker box inside a crowd-ignore region").
Eigen::MatrixXd boxIoa(const std::vector<Box>& rows, const std::vector<Box>& cols);
double boxIoa(const Box& a, const Box& b);

}  // namespace cort::metrics
