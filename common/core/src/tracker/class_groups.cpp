#include "cort/tracker/class_groups.hpp"

#include <algorithm>
#include <stdexcept>

namespace cort {

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto pos = s.find(sep, start);
    parts.push_back(trim(s.substr(start, pos == std::string_view::npos ? s.npos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return parts;
}

std::string knownClasses(const ClassNames& classes) {
  std::string out;
  for (const auto& n : classes.names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

ClassGroups::ClassGroups(const ClassNames& classes, const std::vector<ClassGroupSpec>& specs)
    : group_of_(classes.size(), -1) {
  for (const auto& spec : specs) {
    if (spec.classes.empty()) {
      throw std::invalid_argument("class group '" + spec.name + "' has no classes");
    }
    ClassGroup group;
    for (const auto& name : spec.classes) {
      const auto id = classes.find(name);
      if (!id) {
        throw std::invalid_argument("class group names unknown class '" + name +
                                    "' (known: " + knownClasses(classes) + ")");
      }
      if (group_of_[static_cast<std::size_t>(*id)] != -1) {
        throw std::invalid_argument("class '" + classes.name(*id) + "' is in more than one group");
      }
      group_of_[static_cast<std::size_t>(*id)] = static_cast<int>(groups_.size());
      group.classes.push_back(*id);
    }
    std::sort(group.classes.begin(), group.classes.end());
    if (spec.name.empty()) {
      for (ClassId id : group.classes) group.name += (group.name.empty() ? "" : "+") + classes.name(id);
    } else {
      group.name = spec.name;
    }
    for (const auto& g : groups_) {
      if (g.name == group.name) throw std::invalid_argument("class group '" + g.name + "' is defined twice");
    }
    groups_.push_back(std::move(group));
  }
  for (std::size_t id = 0; id < classes.size(); ++id) {
    if (group_of_[id] != -1) continue;
    group_of_[id] = static_cast<int>(groups_.size());
    groups_.push_back({classes.name(static_cast<ClassId>(id)), {static_cast<ClassId>(id)}});
  }
}

ClassGroups ClassGroups::perClass(const ClassNames& classes) { return ClassGroups(classes, {}); }

ClassGroups ClassGroups::single(const ClassNames& classes) {
  return ClassGroups(classes, {{"all", classes.names()}});
}

std::vector<ClassGroupSpec> ClassGroups::parseSpecs(std::string_view spec) {
  std::vector<ClassGroupSpec> specs;
  for (const auto& group : split(spec, ',')) {
    if (group.empty()) throw std::invalid_argument("empty group in groups '" + std::string(spec) + "'");
    ClassGroupSpec s;
    for (const auto& name : split(group, '+')) {
      if (name.empty()) throw std::invalid_argument("empty class name in group '" + group + "'");
      s.classes.push_back(name);
    }
    specs.push_back(std::move(s));
  }
  return specs;
}

ClassGroups ClassGroups::parse(std::string_view spec, const ClassNames& classes) {
  const std::string s = trim(spec);
  if (s == "per-class") return perClass(classes);
  if (s == "all") return single(classes);
  return ClassGroups(classes, parseSpecs(s));
}

std::string ClassGroups::describe() const {
  std::string out;
  for (const auto& g : groups_) out += (out.empty() ? "" : " | ") + g.name;
  return out;
}

}  // namespace cort
