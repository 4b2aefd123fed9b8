#pragma once
// Class groups: the solver unit. Each group gets its own cost matrices, tracks and worker.
//
// One group per class is CORT's split; one group of every class is the monolithic baseline; a
// group such as car+van+truck lets a detection whose class flickers between compatible classes
// keep its track. Classes that no group names get a group of their own, in class order, so a
// specification only has to mention the classes it joins.

#include <string>
#include <string_view>
#include <vector>

#include "cort/tracker/class_names.hpp"

namespace cort {

struct ClassGroup {
  std::string name;
  std::vector<ClassId> classes;  // ascending
};

// A group as written in a configuration: a name and class names.
struct ClassGroupSpec {
  std::string name;  // empty: the class names joined by '+'
  std::vector<std::string> classes;
};

class ClassGroups {
 public:
  ClassGroups() = default;

  // Throws std::invalid_argument for an unknown class, a class in two groups, an empty group or
  // a duplicate group name.
  ClassGroups(const ClassNames& classes, const std::vector<ClassGroupSpec>& specs);

  static ClassGroups perClass(const ClassNames& classes);
  static ClassGroups single(const ClassNames& classes);  // the monolithic baseline, named "all"

  // "per-class", "all", or groups separated by ',' with classes joined by '+', e.g.
  // "car+van+truck,pedestrian+person".
  static ClassGroups parse(std::string_view spec, const ClassNames& classes);
  static std::vector<ClassGroupSpec> parseSpecs(std::string_view spec);

  std::size_t size() const { return groups_.size(); }
  const ClassGroup& group(std::size_t i) const { return groups_.at(i); }
  int groupOf(ClassId id) const { return group_of_.at(static_cast<std::size_t>(id)); }
  const std::vector<ClassGroup>& groups() const { return groups_; }
  std::string describe() const;  // "Car | Pedestrian | Van+Truck"

 private:
  std::vector<ClassGroup> groups_;
  std::vector<int> group_of_;
};

}  // namespace cort
