#pragma once
// Box overlap metrics. Every function returns a similarity; the association cost is 1 - s.
//
//   IoU   in [0, 1]
//   GIoU  in [-1, 1]  IoU - |C \ (A u B)| / |C|, C the smallest enclosing box
//   DIoU  in [-1, 1]  IoU - rho^2 / c^2, rho the centre distance, c the diagonal of C
//   CIoU  in [-1, 1]  DIoU - alpha v, v = 4/pi^2 (atan(w_a/h_a) - atan(w_b/h_b))^2,
//                     alpha = v / ((1 - IoU) + v)   (Zheng et al., AAAI 2020)
//
// CIoU is clamped to [-1, 1]: far-apart boxes with opposite aspect ratios reach -1.5 in the raw
// formula, and the CORT paper defines the stage-1 cost 1 - CIoU on [0, 2].
// Degenerate boxes never produce NaN: an empty union gives IoU 0, a zero enclosing diagonal gives
// no distance penalty, and aspect angles use atan2 so zero heights are fine.

#include <string_view>

#include "cort/geometry/box.hpp"

namespace cort {

double iou(const Box& a, const Box& b);
double giou(const Box& a, const Box& b);
double diou(const Box& a, const Box& b);
double ciou(const Box& a, const Box& b);

// atan2(w, h): the aspect term of CIoU. Cost matrices compute it once per box instead of once
// per pair (it is the most expensive part of CIoU).
double aspectAngle(const Box& b);
// ciou(a, b) given aspectAngle(a) and aspectAngle(b).
double ciou(const Box& a, const Box& b, double aspect_a, double aspect_b);

enum class BoxMetric { Iou, Giou, Diou, Ciou };

double similarity(BoxMetric metric, const Box& a, const Box& b);
std::string_view toString(BoxMetric metric);

}  // namespace cort
