#pragma once
// Which boxes the tracker accepts, and why it refuses the others: one rule, shared by the
// Tracker, the file readers (cort_io) and the DDS message validation (cort_dds), so a box is
// refused the same way wherever it comes in, before anything is computed from it.
//
// A box is accepted when its four corners are finite and within ±kMaxBoxCoordinate and its
// extent is not negative. The bound is far beyond any image, and small enough that nothing the
// tracker derives from an accepted box can overflow a double: extents and centres stay below
// 2e9, areas, squared distances and the enclosing diagonal of CIoU below 1e19, and the Kalman
// filter's squared noise terms (motion.std_* at most 1000 box sizes, see config_keys.cpp) below
// 1e25, with room for any number of dead-reckoned frames. A finite 1e200 box would instead give
// an infinite area and a NaN cost after the filters had been stepped.

#include <optional>
#include <string>

#include "cort/geometry/box.hpp"

namespace cort {

inline constexpr double kMaxBoxCoordinate = 1e9;

struct BoxProblem {
  enum class Kind { NaN, Infinite, OutOfRange, NegativeWidth, NegativeHeight };
  Kind kind = Kind::NaN;
  const char* field = nullptr;  // "x1", "y1", "x2" or "y2"; nullptr for a negative extent
  double value = 0.0;           // the corner's value
  double limit = kMaxBoxCoordinate;  // the bound it was checked against

  // The problem, after the box's name: describe("detections[3].box") is
  // "detections[3].box.x1 is 1e+200, outside [-1e+09, 1e+09]" or "detections[3].box has negative width".
  std::string describe(const std::string& box_name) const;
};

// The accepted coordinates as messages write them: "[-1e+09, 1e+09]".
std::string coordinateRange(double max_coordinate = kMaxBoxCoordinate);

// Why `value` is not a coordinate the tracker accepts ("is NaN", "is infinite",
// "is 1e+200, outside [-1e+09, 1e+09]"), or nullopt when it is one. `max_coordinate` (> 0) is the
// bound; pass std::numeric_limits<double>::max() to check finiteness alone.
std::optional<std::string> coordinateProblem(double value, double max_coordinate = kMaxBoxCoordinate);

// The first problem of `box` (corners x1, y1, x2, y2 in that order, then the extents), or nullopt
// when the tracker accepts it. `max_coordinate` as for coordinateProblem (a tracker's own output
// boxes are predictions and may leave the bound: their readers check finiteness alone).
std::optional<BoxProblem> findBoxProblem(const Box& box, double max_coordinate = kMaxBoxCoordinate);

}  // namespace cort
