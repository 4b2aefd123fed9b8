#include "cort/tracker/class_names.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace cort {

namespace {
bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}
}  // namespace

ClassNames::ClassNames(std::vector<std::string> names) : names_(std::move(names)) {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i].empty()) throw std::invalid_argument("class name " + std::to_string(i) + " is empty");
    for (std::size_t j = 0; j < i; ++j) {
      if (equalsIgnoreCase(names_[i], names_[j]))
        throw std::invalid_argument("class '" + names_[i] + "' is listed twice");
    }
  }
}

std::optional<ClassId> ClassNames::find(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (equalsIgnoreCase(names_[i], name)) return static_cast<ClassId>(i);
  }
  return std::nullopt;
}

}  // namespace cort
