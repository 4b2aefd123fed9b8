// toYaml and the fingerprint: the configuration's canonical text. It depends only on the values
// (numbers in their shortest exact form, groups under their resolved names, parameters in table
// order), so two spellings of one configuration give one text and one fingerprint.

#include <algorithm>
#include <cstdio>
#include <optional>

#include "config_nodes.hpp"
#include "cort/tracker/config_keys.hpp"

namespace cort::config {

namespace {

YAML::Node namesNode(const std::vector<std::string>& names) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& n : names) list.push_back(n);
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

// Sets node[section][name] (or node[name] for a top-level path), keeping insertion order.
void put(YAML::Node& node, const std::string& path, const std::string& text) {
  const auto dot = path.find('.');
  if (dot == std::string::npos) {
    node[path] = text;
    return;
  }
  const std::string section = path.substr(0, dot);
  if (!node[section].IsMap()) node[section] = YAML::Node(YAML::NodeType::Map);
  YAML::Node child = node[section];
  put(child, path.substr(dot + 1), text);
}

std::size_t tableIndex(const std::string& path) {
  const auto& keys = configKeys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].path == path) return i;
  }
  return keys.size();
}

// A parameter's text as the key itself would write it (an int given for a number reads "1.0").
std::string parameterText(const ParameterOverride& p) {
  if (const ConfigKey* key = findConfigKey(p.key); key != nullptr && key->hasField()) {
    try {
      TrackerConfig scratch;
      key->set(scratch, p.value);
      return formatConfigValue(key->get(scratch));
    } catch (const std::invalid_argument&) {
      // a value of the wrong type: written as it is, for validate() to report
    }
  }
  return formatConfigValue(p.value);
}

void putParameters(YAML::Node& entry, const GroupOverrides& overrides) {
  std::vector<const ParameterOverride*> ordered;
  for (const auto& p : overrides.parameters) ordered.push_back(&p);
  std::stable_sort(ordered.begin(), ordered.end(), [](const ParameterOverride* a, const ParameterOverride* b) {
    return tableIndex(a->key) < tableIndex(b->key);
  });
  for (const ParameterOverride* p : ordered) put(entry, p->key, parameterText(*p));
}

const GroupOverrides* overridesOf(const TrackerConfig& t, const std::string& group) {
  for (const auto& o : t.group_overrides) {
    if (o.group == group) return &o;
  }
  return nullptr;
}

std::string joined(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

}  // namespace

YAML::Node groupsNode(const TrackerConfig& t, bool mapping_form) {
  if (!mapping_form && t.group_overrides.empty() && (t.groups.empty() || t.monolithic_groups)) {
    return YAML::Node(t.monolithic_groups ? "all" : "per-class");
  }
  YAML::Node out(YAML::NodeType::Map);
  std::vector<std::string> written;
  std::optional<ClassGroups> groups;
  std::optional<ClassNames> names;
  try {
    names.emplace(t.classes);
    groups.emplace(makeClassGroups(t, *names));
  } catch (const std::invalid_argument&) {
    groups.reset();  // an invalid configuration: write the groups as they are spelt
  }
  if (groups) {
    const std::size_t configured = t.monolithic_groups ? 1 : t.groups.size();
    for (std::size_t i = 0; i < groups->size(); ++i) {
      const ClassGroup& g = groups->group(i);
      const GroupOverrides* overrides = overridesOf(t, g.name);
      if (i >= configured && overrides == nullptr) continue;
      YAML::Node entry(YAML::NodeType::Map);
      if (i < configured) {
        std::vector<std::string> classes;
        for (ClassId id : g.classes) classes.push_back(names->name(id));
        entry["classes"] = namesNode(classes);
      }
      if (overrides != nullptr) putParameters(entry, *overrides);
      out[g.name] = entry;
      written.push_back(g.name);
    }
  } else {
    for (const ClassGroupSpec& spec : t.groups) {
      const std::string name = spec.name.empty() ? joined(spec.classes, "+") : spec.name;
      YAML::Node entry(YAML::NodeType::Map);
      entry["classes"] = namesNode(spec.classes);
      if (const GroupOverrides* overrides = overridesOf(t, name)) putParameters(entry, *overrides);
      out[name] = entry;
      written.push_back(name);
    }
  }
  // Parameters of a group that does not exist: kept, for validate() to name.
  for (const GroupOverrides& o : t.group_overrides) {
    if (std::find(written.begin(), written.end(), o.group) != written.end()) continue;
    YAML::Node entry(YAML::NodeType::Map);
    putParameters(entry, o);
    out[o.group] = entry;
  }
  return out;
}

YAML::Node configNode(const CortConfig& c) {
  const TrackerConfig& t = c.tracker;
  YAML::Node root(YAML::NodeType::Map);
  for (const ConfigKey& key : configKeys()) {
    switch (key.type) {
      case ConfigType::Names:
        root[key.path] = namesNode(t.classes);
        break;
      case ConfigType::Groups:
        root[key.path] = groupsNode(t, false);
        break;
      default:
        put(root, key.path, key.hasField() ? formatConfigValue(key.get(t)) : std::string(toString(c.mode)));
    }
  }
  return root;
}

std::string toYaml(const CortConfig& config) {
  YAML::Emitter out;
  out << configNode(config);
  return std::string(out.c_str()) + "\n";
}

std::uint64_t configFingerprint(const CortConfig& config) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;  // 64-bit FNV-1a
  for (const unsigned char byte : toYaml(config)) {
    hash ^= byte;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string formatFingerprint(std::uint64_t fingerprint) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(fingerprint));
  return text;
}

}  // namespace cort::config
