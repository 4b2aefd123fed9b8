#include "cort/geometry/box_check.hpp"

#include <cmath>
#include <cstdio>

namespace cort {

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace

std::string coordinateRange(double max_coordinate) {
  return "[" + number(-max_coordinate) + ", " + number(max_coordinate) + "]";
}

namespace {

std::string outsideText(double value, double max_coordinate) {
  return "is " + number(value) + ", outside " + coordinateRange(max_coordinate);
}

}  // namespace

std::string BoxProblem::describe(const std::string& box_name) const {
  switch (kind) {
    case Kind::NaN: return box_name + "." + field + " is NaN";
    case Kind::Infinite: return box_name + "." + field + " is infinite";
    case Kind::OutOfRange: return box_name + "." + field + " " + outsideText(value, limit);
    case Kind::NegativeWidth: return box_name + " has negative width";
    case Kind::NegativeHeight: return box_name + " has negative height";
  }
  return box_name + " is invalid";
}

std::optional<std::string> coordinateProblem(double value, double max_coordinate) {
  if (std::isnan(value)) return std::string("is NaN");
  if (std::isinf(value)) return std::string("is infinite");
  if (std::fabs(value) > max_coordinate) return outsideText(value, max_coordinate);
  return std::nullopt;
}

std::optional<BoxProblem> findBoxProblem(const Box& box, double max_coordinate) {
  const double corners[] = {box.x1, box.y1, box.x2, box.y2};
  static const char* const names[] = {"x1", "y1", "x2", "y2"};
  for (int c = 0; c < 4; ++c) {
    const double v = corners[c];
    using Kind = BoxProblem::Kind;
    if (std::isnan(v)) return BoxProblem{Kind::NaN, names[c], v, max_coordinate};
    if (std::isinf(v)) return BoxProblem{Kind::Infinite, names[c], v, max_coordinate};
    if (std::fabs(v) > max_coordinate) return BoxProblem{Kind::OutOfRange, names[c], v, max_coordinate};
  }
  if (box.x2 < box.x1) return BoxProblem{BoxProblem::Kind::NegativeWidth, nullptr, 0.0, max_coordinate};
  if (box.y2 < box.y1) return BoxProblem{BoxProblem::Kind::NegativeHeight, nullptr, 0.0, max_coordinate};
  return std::nullopt;
}

bool Box::isValid() const { return !findBoxProblem(*this); }

}  // namespace cort
