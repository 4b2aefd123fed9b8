// The strict reader: every key is looked up in the key table, so the table's types and ranges are
// checked where the value is, with its line. classes, groups and mode are read by hand.

#include "cort/config/tracker_config_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include "config_nodes.hpp"
#include "yaml_document.hpp"
#include "cort/tracker/config_keys.hpp"

namespace cort::config {

namespace {

std::string joined(const std::vector<std::string>& names) { return joinedNames(names); }

bool isSection(const std::string& name) {
  for (const ConfigSection& s : configSections()) {
    if (!s.name.empty() && s.name == name) return true;
  }
  return false;
}

// The sections a class group may hold: those with a per-group key.
bool isGroupSection(const std::string& name) {
  for (const ConfigKey& k : configKeys()) {
    if (k.per_group && k.section() == name) return true;
  }
  return false;
}

std::vector<std::string> topLevelNames() {
  std::vector<std::string> names;
  for (const ConfigKey& k : configKeys()) {
    const std::string n = k.section().empty() ? k.path : k.section();
    if (names.empty() || names.back() != n) names.push_back(n);
  }
  return names;
}

std::vector<std::string> sectionKeys(const std::string& section, bool per_group_only) {
  std::vector<std::string> names;
  for (const ConfigKey& k : configKeys()) {
    if (k.section() == section && (k.per_group || !per_group_only)) names.push_back(k.name());
  }
  return names;
}

std::vector<std::string> groupEntryKeys(bool list_form) {
  std::vector<std::string> names;
  if (list_form) names.push_back("name");
  names.push_back("classes");
  for (const ConfigSection& s : configSections()) {
    if (isGroupSection(s.name)) names.push_back(s.name);
  }
  return names;
}

// A group entry that names no classes: it sets parameters of an existing group, and that group
// must exist (checked once the whole file is read, with this entry's line).
struct GroupReference {
  std::string name;
  YAML::Mark mark;
};

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  // Reads every key; the ranges of single keys are checked, the rest is validate()'s.
  CortConfig read(const YAML::Node& root) {
    CortConfig c;
    if (root.IsNull()) return c;  // an empty file is the defaults
    if (!root.IsMap()) fail(root.Mark(), "the configuration must be a mapping");
    TrackerConfig& t = c.tracker;
    for (const auto& entry : root) {
      const std::string name = keyName(entry.first);
      const YAML::Node& value = entry.second;
      const ConfigKey* key = findConfigKey(name);
      if (name == "classes") {
        t.classes = names(value, "classes");
      } else if (name == "groups") {
        readGroups(value, t);
      } else if (name == "mode") {
        c.mode = parseTrackerMode(std::get<std::string>(read(value, *key, "mode")));
      } else if (key != nullptr && key->hasField()) {
        key->set(t, read(value, *key, name));
      } else if (isSection(name)) {
        readSection(value, name, name, false, [&](const ConfigKey& k, ConfigValue v) { k.set(t, std::move(v)); });
      } else {
        fail(entry.first.Mark(), "unknown key '" + name + "' (known: " + joined(topLevelNames()) + ")");
      }
    }
    nameUnnamedGroups(t);
    return c;
  }

  // Every group an entry without classes refers to must exist.
  void checkGroupReferences(const TrackerConfig& t) const {
    if (references_.empty()) return;
    try {
      const ClassNames names(t.classes);
      const ClassGroups groups = makeClassGroups(t, names);
      for (const GroupReference& r : references_) {
        try {
          (void)findClassGroup(groups, names, r.name);
        } catch (const std::invalid_argument& e) {
          fail(r.mark, e.what());
        }
      }
    } catch (const std::invalid_argument&) {
      // bad classes or groups: validate() says so
    }
  }

  [[noreturn]] void fail(const YAML::Mark& at, const std::string& message) const { failAt(source_, at, message); }

 private:
  using Sink = std::function<void(const ConfigKey&, ConfigValue)>;

  std::string keyName(const YAML::Node& key) const {
    if (!key.IsScalar()) fail(key.Mark(), "a key must be a name");
    return key.Scalar();
  }

  void requireMap(const YAML::Node& n, const std::string& shown) const {
    if (!n.IsMap()) fail(n.Mark(), "'" + shown + "' must be a mapping");
  }

  std::string text(const YAML::Node& n, const std::string& shown) const {
    if (!n.IsScalar()) fail(n.Mark(), "'" + shown + "' must be a string");
    return n.Scalar();
  }

  std::vector<std::string> names(const YAML::Node& n, const std::string& shown) const {
    if (!n.IsSequence()) fail(n.Mark(), "'" + shown + "' must be a list");
    std::vector<std::string> out;
    for (const auto& item : n) out.push_back(text(item, shown));
    return out;
  }

  // One value of `key`, spelt `shown` in messages ("track.in_patience", "groups.Car.stage1.max_cost").
  ConfigValue read(const YAML::Node& n, const ConfigKey& key, const std::string& shown) const {
    return readScalarValue(n, key, shown, source_);
  }

  // The keys of one section; `prefix` is how messages spell the section ("stage1",
  // "groups.Car.stage1"), `group` restricts it to the per-group keys.
  void readSection(const YAML::Node& n, const std::string& section, const std::string& prefix, bool group,
                   const Sink& sink) const {
    requireMap(n, prefix);
    for (const auto& entry : n) {
      const std::string name = keyName(entry.first);
      const ConfigKey* key = findConfigKey(section + "." + name);
      if (key == nullptr) {
        fail(entry.first.Mark(),
             "unknown key '" + prefix + "." + name + "' (known: " + joined(sectionKeys(section, group)) + ")");
      }
      if (group && !key->per_group) {
        fail(entry.first.Mark(), "'" + prefix + "." + name + "' cannot be set per class group (known: " +
                                     joined(sectionKeys(section, true)) + ")");
      }
      sink(*key, read(entry.second, *key, prefix + "." + name));
    }
  }

  void readGroups(const YAML::Node& n, TrackerConfig& t) {
    t.groups.clear();
    t.group_overrides.clear();
    t.monolithic_groups = false;
    unnamed_.clear();
    references_.clear();
    if (n.IsScalar()) {
      const std::string spec = n.Scalar();
      if (spec == "per-class") return;
      if (spec == "all") {
        t.monolithic_groups = true;
        return;
      }
      try {
        t.groups = ClassGroups::parseSpecs(spec);
      } catch (const std::invalid_argument& e) {
        fail(n.Mark(), std::string("'groups': ") + e.what());
      }
      return;
    }
    if (n.IsSequence()) {
      std::size_t i = 0;
      for (const auto& item : n) {
        requireMap(item, "groups[" + std::to_string(i) + "]");
        std::optional<std::string> name;
        if (item["name"]) name = text(item["name"], "groups[" + std::to_string(i) + "].name");
        readGroupEntry(item, item.Mark(), name, "groups[" + std::to_string(i) + "]", true, t);
        ++i;
      }
      return;
    }
    if (n.IsMap()) {
      for (const auto& entry : n) {
        const std::string name = keyName(entry.first);
        if (entry.second.IsNull()) {  // "Pedestrian:" with nothing under it
          references_.push_back({name, entry.first.Mark()});
          continue;
        }
        requireMap(entry.second, "groups." + name);
        readGroupEntry(entry.second, entry.first.Mark(), name, "groups." + name, false, t);
      }
      return;
    }
    fail(n.Mark(), "'groups' must be per-class, all, a 'A+B,C' string, a list or a mapping");
  }

  // One group: its classes (a configured group) and the parameters it sets for itself.
  // `at` is where the entry starts, for its errors.
  void readGroupEntry(const YAML::Node& n, const YAML::Mark& at, const std::optional<std::string>& name,
                      const std::string& where, bool list_form, TrackerConfig& t) {
    const std::string prefix = name ? "groups." + *name : where;
    std::optional<std::vector<std::string>> classes;
    std::vector<ParameterOverride> parameters;
    for (const auto& entry : n) {
      const std::string key = keyName(entry.first);
      if (key == "name" && list_form) continue;  // read by the caller
      if (key == "classes") {
        classes = names(entry.second, prefix + ".classes");
      } else if (isGroupSection(key)) {
        readSection(entry.second, key, prefix + "." + key, true, [&](const ConfigKey& k, ConfigValue v) {
          parameters.push_back({k.path, std::move(v)});
        });
      } else if (isSection(key)) {
        fail(entry.first.Mark(), "'" + prefix + "." + key + "': " + key + " cannot be set per class group (known: " +
                                     joined(groupEntryKeys(list_form)) + ")");
      } else {
        fail(entry.first.Mark(),
             "unknown key '" + prefix + "." + key + "' (known: " + joined(groupEntryKeys(list_form)) + ")");
      }
    }
    if (classes) {
      t.groups.push_back({name.value_or(""), *classes});
      if (!name) {
        // Its name ("Car+Van") comes from the classes: known once the whole file is read.
        unnamed_.push_back({t.groups.size() - 1, std::move(parameters)});
        return;
      }
    } else {
      if (!name) fail(at, "'" + where + "' needs classes or a name");
      references_.push_back({*name, at});
    }
    for (auto& p : parameters) setGroupParameter(t, *name, p.key, std::move(p.value));
  }

  // Parameters of configured groups that have no name of their own ("- classes: [Car, Van]").
  void nameUnnamedGroups(TrackerConfig& t) {
    if (unnamed_.empty()) return;
    try {
      const ClassNames names(t.classes);
      const ClassGroups groups(names, t.groups);
      for (auto& [index, parameters] : unnamed_) {
        for (auto& p : parameters) setGroupParameter(t, groups.group(index).name, p.key, std::move(p.value));
      }
    } catch (const std::invalid_argument&) {
      // bad classes or groups: validate() says so
    }
  }

  const std::string& source_;
  std::vector<std::pair<std::size_t, std::vector<ParameterOverride>>> unnamed_;
  std::vector<GroupReference> references_;
};

CortConfig fromNode(const YAML::Node& root, const std::string& source) {
  Reader reader(source);
  CortConfig c = reader.read(root);
  reader.checkGroupReferences(c.tracker);
  try {
    validate(c.tracker);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return c;
}

// Before "groups.<name>...=value": `groups` in its mapping form, so that the override lands on
// the group of that name whatever form the file used (per-class, all, "A+B,C", a list).
void toGroupMapping(YAML::Node& root, const std::string& source) {
  const YAML::Node groups = root["groups"];
  if (groups.IsMap()) return;
  root["groups"] = groupsNode(Reader(source).read(root).tracker, true);
}

}  // namespace

CortConfig parseConfig(const std::string& yaml, const std::string& source, const std::vector<std::string>& overrides) {
  YAML::Node root = loadOneDocument(yaml, source);
  // Before "groups.<name>...=value": `groups` in its mapping form (toGroupMapping).
  const OverridePrepare groups_first = [&](YAML::Node& tree, const std::vector<std::string>& keys) {
    if (keys.size() >= 2 && keys[0] == "groups") toGroupMapping(tree, source);
  };
  for (const auto& o : overrides) {
    applyOverride(root, o, source, groups_first);
    try {
      (void)fromNode(root, source);
    } catch (const ConfigError& e) {
      throw ConfigError("--set " + o + ": " + e.what());
    }
  }
  return fromNode(root, source);
}

CortConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  return parseConfig(readConfigFile(path), path, overrides);
}

}  // namespace cort::config
