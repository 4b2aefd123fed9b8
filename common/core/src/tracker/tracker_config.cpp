#include "cort/tracker/tracker_config.hpp"

#include <algorithm>
#include <stdexcept>

#include "cort/tracker/config_keys.hpp"

namespace cort {

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

// Every key's range, and the rules between keys. `prefix` names a group's keys in the messages:
// "groups.Pedestrian.".
void validateKeys(const TrackerConfig& c, const std::string& prefix) {
  for (const ConfigKey& key : configKeys()) {
    if (key.hasField() && !key.inRange(key.get(c))) {
      throw std::invalid_argument(prefix + key.path + " must be " + key.rangeText());
    }
  }
  require(!c.recovery.enabled || c.recovery.min_score <= c.min_score,
          prefix + "recovery.min_score must not exceed " + prefix + "detection.min_score");
}

std::string groupNames(const ClassGroups& groups) {
  std::string names;
  for (const ClassGroup& g : groups.groups()) names += (names.empty() ? "" : ", ") + g.name;
  return names;
}

void applyOverrides(TrackerConfig& c, const GroupOverrides& overrides) {
  for (const ParameterOverride& p : overrides.parameters) {
    const ConfigKey* key = findConfigKey(p.key);
    const std::string where = "groups." + overrides.group + "." + p.key;
    require(key != nullptr, where + ": unknown key");
    require(key->per_group && key->hasField(), where + ": " + p.key + " cannot be set per class group");
    try {
      key->set(c, p.value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("groups." + overrides.group + "." + e.what());
    }
  }
}

}  // namespace

void applyMode(TrackerConfig& config, TrackerMode mode) {
  switch (mode) {
    case TrackerMode::Cort:
      break;
    case TrackerMode::Monolithic:
      config.monolithic_groups = true;
      config.assignment.algorithm = AssignmentKind::Hungarian;
      // One problem with the top-level parameters: the configured groups are gone, and so are
      // their parameters (monolithicDropsOverrides names them, for the tools to say so).
      config.group_overrides.erase(std::remove_if(config.group_overrides.begin(), config.group_overrides.end(),
                                                  [](const GroupOverrides& g) { return g.group != "all"; }),
                                   config.group_overrides.end());
      break;
    case TrackerMode::IouOnly:
      config.stage2.enabled = false;
      for (GroupOverrides& g : config.group_overrides) {
        auto& p = g.parameters;
        p.erase(
            std::remove_if(p.begin(), p.end(), [](const ParameterOverride& o) { return o.key == "stage2.enabled"; }),
            p.end());
      }
      break;
  }
}

std::vector<std::string> monolithicDropsOverrides(const TrackerConfig& config) {
  std::vector<std::string> groups;
  for (const GroupOverrides& g : config.group_overrides) {
    if (g.group != "all" && !g.parameters.empty()) groups.push_back(g.group);
  }
  return groups;
}

TrackerMode parseTrackerMode(const std::string& name) {
  if (name == "cort") return TrackerMode::Cort;
  if (name == "monolithic") return TrackerMode::Monolithic;
  if (name == "iou-only") return TrackerMode::IouOnly;
  throw std::invalid_argument("unknown mode '" + name + "' (expected cort, monolithic or iou-only)");
}

const char* toString(TrackerMode mode) {
  switch (mode) {
    case TrackerMode::Cort:
      return "cort";
    case TrackerMode::Monolithic:
      return "monolithic";
    case TrackerMode::IouOnly:
      return "iou-only";
  }
  return "?";
}

void validate(const TrackerConfig& c) {
  require(!c.classes.empty(), "classes must list at least one class");
  validateKeys(c, "");
  const ClassNames names(c.classes);                     // throws on duplicates
  const ClassGroups groups = makeClassGroups(c, names);  // throws on bad groups
  for (std::size_t i = 0; i < c.group_overrides.size(); ++i) {
    const GroupOverrides& o = c.group_overrides[i];
    for (std::size_t j = 0; j < i; ++j) {
      require(c.group_overrides[j].group != o.group, "groups." + o.group + ": the group's parameters are given twice");
    }
    validateKeys(groupConfig(c, findClassGroup(groups, names, o.group)), "groups." + o.group + ".");
  }
}

const ClassGroup& findClassGroup(const ClassGroups& groups, const ClassNames& classes, const std::string& name) {
  for (const ClassGroup& g : groups.groups()) {
    if (g.name == name) return g;
  }
  std::string message = "groups." + name + ": no class group of that name (groups: " + groupNames(groups) + ")";
  if (const auto id = classes.find(name)) {
    message += "; class " + classes.name(*id) + " is in group " +
               groups.group(static_cast<std::size_t>(groups.groupOf(*id))).name;
  }
  throw std::invalid_argument(message);
}

ClassGroups makeClassGroups(const TrackerConfig& config, const ClassNames& classes) {
  if (config.monolithic_groups) return ClassGroups::single(classes);
  return ClassGroups(classes, config.groups);
}

TrackerConfig groupConfig(const TrackerConfig& config, const ClassGroup& group) {
  TrackerConfig c = config;
  c.group_overrides.clear();
  for (const GroupOverrides& o : config.group_overrides) {
    if (o.group == group.name) applyOverrides(c, o);
  }
  return c;
}

void setGroupParameter(TrackerConfig& config, const std::string& group, const std::string& key, ConfigValue value) {
  auto g = std::find_if(config.group_overrides.begin(), config.group_overrides.end(),
                        [&](const GroupOverrides& o) { return o.group == group; });
  if (g == config.group_overrides.end()) {
    config.group_overrides.push_back({group, {}});
    g = std::prev(config.group_overrides.end());
  }
  for (ParameterOverride& p : g->parameters) {
    if (p.key == key) {
      p.value = std::move(value);
      return;
    }
  }
  g->parameters.push_back({key, std::move(value)});
}

double lowestSolvedScore(const TrackerConfig& config) {
  return config.recovery.enabled ? config.recovery.min_score : config.min_score;
}

}  // namespace cort
