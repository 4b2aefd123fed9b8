#include "cort/geometry/box_similarity.hpp"

#include <algorithm>
#include <cmath>

namespace cort {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Overlap {
  double intersection;
  double union_area;
  double iou;
};

Overlap overlap(const Box& a, const Box& b) {
  const double iw = std::max(0.0, std::min(a.x2, b.x2) - std::max(a.x1, b.x1));
  const double ih = std::max(0.0, std::min(a.y2, b.y2) - std::max(a.y1, b.y1));
  const double inter = iw * ih;
  const double uni = a.area() + b.area() - inter;
  return {inter, uni, uni > 0.0 ? inter / uni : 0.0};
}

// rho^2 / c^2: squared centre distance over the squared diagonal of the enclosing box.
double centreDistancePenalty(const Box& a, const Box& b) {
  const double cw = std::max(a.x2, b.x2) - std::min(a.x1, b.x1);
  const double ch = std::max(a.y2, b.y2) - std::min(a.y1, b.y1);
  const double c2 = cw * cw + ch * ch;
  if (c2 <= 0.0) return 0.0;
  const double dx = a.cx() - b.cx();
  const double dy = a.cy() - b.cy();
  return (dx * dx + dy * dy) / c2;
}

}  // namespace

double iou(const Box& a, const Box& b) { return overlap(a, b).iou; }

double giou(const Box& a, const Box& b) {
  const Overlap o = overlap(a, b);
  const double enclosing =
      (std::max(a.x2, b.x2) - std::min(a.x1, b.x1)) * (std::max(a.y2, b.y2) - std::min(a.y1, b.y1));
  if (enclosing <= 0.0) return o.iou;
  return o.iou - (enclosing - o.union_area) / enclosing;
}

double diou(const Box& a, const Box& b) { return iou(a, b) - centreDistancePenalty(a, b); }

double aspectAngle(const Box& b) { return std::atan2(b.width(), b.height()); }

double ciou(const Box& a, const Box& b) { return ciou(a, b, aspectAngle(a), aspectAngle(b)); }

double ciou(const Box& a, const Box& b, double aspect_a, double aspect_b) {
  const double i = iou(a, b);
  const double angle = aspect_a - aspect_b;
  const double v = 4.0 / (kPi * kPi) * angle * angle;
  // alpha weights the aspect term by how much overlap is left to gain; v == 0 means no aspect
  // penalty at all, which also avoids 0/0 for identical boxes.
  const double alpha = v > 0.0 ? v / ((1.0 - i) + v) : 0.0;
  const double raw = i - centreDistancePenalty(a, b) - alpha * v;
  return std::clamp(raw, -1.0, 1.0);
}

double similarity(BoxMetric metric, const Box& a, const Box& b) {
  switch (metric) {
    case BoxMetric::Iou: return iou(a, b);
    case BoxMetric::Giou: return giou(a, b);
    case BoxMetric::Diou: return diou(a, b);
    case BoxMetric::Ciou: return ciou(a, b);
  }
  return iou(a, b);
}

std::string_view toString(BoxMetric metric) {
  switch (metric) {
    case BoxMetric::Iou: return "iou";
    case BoxMetric::Giou: return "giou";
    case BoxMetric::Diou: return "diou";
    case BoxMetric::Ciou: return "ciou";
  }
  return "?";
}

}  // namespace cort
