#pragma once
// The table of configuration keys: one entry per key of the YAML configuration, with its type,
// range, default, documentation, whether a class group may set its own value, and typed access
// to the TrackerConfig field it sets.
//
// Everything that knows the key list is made from this table: validate(), cort_config's reader
// and writer, the key reference in deploy/config/README.md and the JSON schema
// deploy/config/cort-config.schema.json (`cort-config reference` and `cort-config schema`). A key
// is added here, once; the defaults are those of a default-constructed TrackerConfig.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cort/tracker/config_value.hpp"
#include "cort/tracker/tracker_config.hpp"

namespace cort {

enum class ConfigType {
  Boolean,
  Integer,
  Number,  // finite
  Choice,  // one of `choices`
  Names,   // `classes`: a list of names
  Groups,  // `groups`: per-class, all, "A+B,C", a list or a mapping (see class_groups.hpp)
};

struct ConfigBound {
  double value = 0.0;
  bool inclusive = true;
};

struct ConfigKey {
  std::string path;  // "stage1.max_cost"; a top-level key has no '.'
  ConfigType type = ConfigType::Number;
  std::optional<ConfigBound> min, max;  // Integer and Number only
  std::vector<std::string> choices;     // Choice only: the names, in documentation order
  bool per_group = false;               // a class group may set its own value: groups.<name>.<path>
  std::string doc;                      // Markdown: the key reference's "meaning" column
  // The TrackerConfig field. Empty for classes, groups and mode, which cort_config reads and
  // writes by hand (mode belongs to cort_config's CortConfig and is applied by the caller).
  std::function<ConfigValue(const TrackerConfig&)> get;
  // Throws std::invalid_argument naming the key for a value of the wrong type or an unknown
  // choice; an int is taken for a number. Ranges are not checked here: validate() does that.
  std::function<void(TrackerConfig&, const ConfigValue&)> set;

  std::string section() const;  // "stage1"; "" for a top-level key
  std::string name() const;     // "max_cost"
  bool hasField() const { return static_cast<bool>(get); }
  // The default as YAML writes it: "0.7", "ciou", "[object]", "per-class".
  std::string defaultText() const;
  // Whether `value` is within min/max; a number must also be finite. True for other types.
  bool inRange(const ConfigValue& value) const;
  // The range as an error message says it: ">= 1", "in (0, 2]", "> 0", "finite"; "" for none.
  std::string rangeText() const;
};

// A heading of the key reference: the top level ("") or a section such as "stage1", with the
// prose that goes around its key table.
struct ConfigSection {
  std::string name;
  std::string title;  // after the heading: "geometry"
  std::string intro;  // Markdown before the table
  std::string notes;  // Markdown after the table
};

const std::vector<ConfigKey>& configKeys();             // in reference and YAML order
const std::vector<ConfigSection>& configSections();     // the top level first, then in YAML order
const ConfigKey* findConfigKey(std::string_view path);  // nullptr for an unknown path

}  // namespace cort
