#pragma once
// Axis-aligned bounding box in pixel coordinates, stored as corners.
//
// Corners (x1, y1, x2, y2) are the representation every metric in geometry.hpp works on; the
// MOTChallenge (x, y, w, h) and the Kalman (cx, cy, w, h) forms are conversions at the edges.

#include <cmath>

namespace cort {

struct Box {
  double x1 = 0.0;
  double y1 = 0.0;
  double x2 = 0.0;
  double y2 = 0.0;

  static Box fromXywh(double x, double y, double w, double h) { return {x, y, x + w, y + h}; }
  static Box fromCenter(double cx, double cy, double w, double h) {
    return {cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0};
  }

  double width() const { return x2 - x1; }
  double height() const { return y2 - y1; }
  double cx() const { return (x1 + x2) / 2.0; }
  double cy() const { return (y1 + y2) / 2.0; }
  double area() const { return width() * height(); }

  // A box the tracker accepts: finite corners within ±kMaxBoxCoordinate and non-negative extent
  // (box_check.hpp has the rule and says why a box fails it). Zero-area boxes are legal (every
  // metric handles them) but negative ones mean corrupted input.
  bool isValid() const;

  bool operator==(const Box& o) const {
    return x1 == o.x1 && y1 == o.y1 && x2 == o.x2 && y2 == o.y2;
  }
  bool operator!=(const Box& o) const { return !(*this == o); }
};

}  // namespace cort
