#pragma once
// What convert.cpp and group_state.cpp both need to turn messages into core types and back, and
// to name the field a refusal is about (private to cort_dds).

#include <cstddef>
#include <stdexcept>
#include <string>

#include "cort/geometry/box.hpp"
#include "cort.h"

namespace cort::dds {

// The field name of array element i ("detections[3]"), built only when there is an error to
// report: validation runs on every incoming message.
inline std::string element(const char* array, std::size_t i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

// Refuses an array longer than `limit`: "PREFIXtracks has N elements, more than the limit of L".
inline void checkSize(const std::string& prefix, const char* array, std::size_t size, std::size_t limit) {
  if (size > limit)
    throw std::invalid_argument(prefix + array + " has " + std::to_string(size) + " elements, more than the limit of " +
                                std::to_string(limit));
}

inline msg::BoundingBox toBoxMessage(const Box& box) {
  msg::BoundingBox m;
  m.x1(box.x1);
  m.y1(box.y1);
  m.x2(box.x2);
  m.y2(box.y2);
  return m;
}

inline Box toBox(const msg::BoundingBox& m) { return {m.x1(), m.y1(), m.x2(), m.y2()}; }

}  // namespace cort::dds
