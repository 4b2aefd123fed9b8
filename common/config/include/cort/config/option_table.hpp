#pragma once
// A process's YAML configuration made from one table of keys, as the tracker's is made from
// config_keys.hpp: the strict reader (unknown keys, types and ranges are errors naming
// FILE:LINE and the key), --set overrides, the canonical YAML of --print-config, the key
// reference (markdown) and the JSON schema all come from the table. cort-detector and cort-reid
// each have one (services/*/…_config.cpp); the tracker keeps its own, whose keys also set
// per-group parameters.
//
// The reader gives every key's value by path (defaults filled in); the process turns those into
// its options struct in one place.

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "cort/config/tracker_config_yaml.hpp"  // ConfigError
#include "cort/tracker/config_keys.hpp"

namespace cort::config {

// A key's value: a scalar (bool, int, number, choice or text), a list of numbers, or a mapping of
// names to names or to integers.
using OptionValue = std::variant<bool, int, double, std::string, std::vector<double>,
                                 std::map<std::string, std::string>, std::map<std::string, int>>;

enum class OptionKind {
  Scalar,   // rule.type: Boolean, Integer, Number or Choice, as the tracker's keys
  Text,     // a string; may be empty when the default is
  Numbers,  // `count` numbers, each within rule.min/max (Integer rule: whole numbers)
  NameMap,  // name -> name
  Counts,   // name -> integer within rule.min/max
};

struct OptionKey {
  ConfigKey rule;  // path, type (of a scalar or of a list's items), range, choices, doc
  OptionKind kind = OptionKind::Scalar;
  std::size_t count = 0;  // Numbers: how many
  OptionValue default_value;
};

using OptionValues = std::map<std::string, OptionValue>;  // path -> value, every key

struct OptionTable {
  std::string program;                // "cort-detector"
  std::string title;                  // "cort-detector configuration", the schema's title
  std::string table_source;           // where the table is, for the generated files' notes
  std::vector<OptionKey> keys;        // in reference and YAML order
  std::vector<ConfigSection> sections;  // the top level ("") first

  const OptionKey* find(const std::string& path) const;
  OptionValues defaults() const;
};

// Reads `yaml` (one document) against `table`, then the overrides ("key.path=VALUE") in order.
// Throws ConfigError "SOURCE:LINE: message" or "--set KEY=VALUE: message".
OptionValues parseOptions(const OptionTable& table, const std::string& yaml, const std::string& source,
                          const std::vector<std::string>& overrides = {});
// `path` empty: the defaults, with the overrides (messages then name no source).
OptionValues loadOptions(const OptionTable& table, const std::string& path, const std::vector<std::string>& overrides = {});

// Every key, in table order, as YAML: what --print-config shows; it reads back to itself.
std::string optionsYaml(const OptionTable& table, const OptionValues& values);

// Typed access for the code that turns values into options; a wrong type is a logic error.
bool boolOption(const OptionValues& v, const std::string& path);
int intOption(const OptionValues& v, const std::string& path);
double numberOption(const OptionValues& v, const std::string& path);
const std::string& textOption(const OptionValues& v, const std::string& path);
const std::vector<double>& numbersOption(const OptionValues& v, const std::string& path);
const std::map<std::string, std::string>& nameMapOption(const OptionValues& v, const std::string& path);
const std::map<std::string, int>& countsOption(const OptionValues& v, const std::string& path);

// Markdown: a heading, prose and key table per section (as the tracker's "## Keys").
std::string optionsReferenceMarkdown(const OptionTable& table);
// `readme` with the text between "<!-- BEGIN <program> reference ... -->" and
// "<!-- END <program> reference -->" replaced by optionsReferenceMarkdown(table).
std::string withOptionsReference(const OptionTable& table, const std::string& readme);
// A JSON Schema (draft 2020-12) of the files, in the vocabulary of config_schema.cpp.
std::string optionsSchemaJson(const OptionTable& table);

}  // namespace cort::config
