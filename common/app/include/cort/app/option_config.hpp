#pragma once
// The configuration of a process whose keys are an OptionTable (cort-detector, cort-reid), built
// the same way in each: -c FILE (none: the table's defaults), then the --set overrides in order,
// then the tool's shortcut options (e.g. cort-detector's --backend), each a KEY=VALUE too.
// Errors, as effective_config.hpp's: the file missing or malformed is config::ConfigError
// (exit 1); an override that does not apply is UsageError (exit 2).

#include <string>
#include <vector>

#include "cort/config/option_table.hpp"

namespace cort::app {

config::OptionValues effectiveOptions(const config::OptionTable& table, const std::string& path,
                                      const std::vector<std::string>& overrides);

// `text` as a double-quoted YAML scalar, for a shortcut's KEY=VALUE ("a\"b" for a"b).
std::string yamlQuoted(const std::string& text);

}  // namespace cort::app
