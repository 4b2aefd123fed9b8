#pragma once
// What every strict YAML reader of cort_config shares (the tracker's configuration and the key
// tables of cort-detector and cort-reid): one document with no key given twice, --set overrides
// applied to the tree, a key's scalar value read and checked against its rule, and errors that
// name "SOURCE:LINE". Throws ConfigError.

#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/tracker/config_keys.hpp"

namespace cort::config {

// "SOURCE:LINE: " for a position in `source` (no line when the mark has none; nothing for an
// empty source: the defaults, with overrides only).
std::string positionPrefix(const std::string& source, const YAML::Mark& mark);
[[noreturn]] void failAt(const std::string& source, const YAML::Mark& mark, const std::string& message);

std::string joinedNames(const std::vector<std::string>& names);  // "a, b, c"

// The file's text; ConfigError "PATH: cannot open configuration file".
std::string readConfigFile(const std::string& path);

// The one YAML document of `yaml` (a null node for an empty text), with no key given twice.
// A syntax error, a duplicate key or a second document is an error with its line.
YAML::Node loadOneDocument(const std::string& yaml, const std::string& source);

// Sets root[a][b]... = VALUE for the override "a.b=VALUE" (the value is YAML), creating mappings
// on the way. `prepare`, when given, sees the tree and the key path first (the tracker turns
// `groups` into its mapping form there). Errors read "--set a.b=VALUE: why".
using OverridePrepare = std::function<void(YAML::Node& root, const std::vector<std::string>& keys)>;
void applyOverride(YAML::Node& root, const std::string& override_text, const std::string& source,
                   const OverridePrepare& prepare = {});

// The value of a Boolean, Integer, Number or Choice key, its type and range checked; `shown` is
// how messages spell the key ("stage1.max_cost", "groups.Car.stage1.max_cost").
ConfigValue readScalarValue(const YAML::Node& n, const ConfigKey& key, const std::string& shown,
                            const std::string& source);

}  // namespace cort::config
