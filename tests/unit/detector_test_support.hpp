#pragma once
// What the cort-detector backend tests share: their class table, and the message of what a call throws.

#include <exception>
#include <functional>
#include <string>

#include "cort/tracker/class_names.hpp"

namespace cort::detector::test_support {

inline const ClassNames& classes() {
  static const ClassNames names({"Car", "Pedestrian", "Cyclist"});
  return names;
}

// What `f` throws, or "" when it returns.
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace cort::detector::test_support
