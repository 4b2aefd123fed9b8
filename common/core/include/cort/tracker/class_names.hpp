#pragma once
// The configured object classes: names in a fixed order, the position being the ClassId.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cort/tracker/detection.hpp"

namespace cort {

class ClassNames {
 public:
  ClassNames() = default;
  explicit ClassNames(std::vector<std::string> names);

  // Case-insensitive lookup: KITTI writes "Car", configurations often say "car".
  std::optional<ClassId> find(std::string_view name) const;
  const std::string& name(ClassId id) const { return names_.at(static_cast<std::size_t>(id)); }
  std::size_t size() const { return names_.size(); }
  bool empty() const { return names_.empty(); }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

}  // namespace cort
