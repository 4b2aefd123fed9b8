#include "cort/app/option_config.hpp"

#include "cort/app/run_main.hpp"

namespace cort::app {

config::OptionValues effectiveOptions(const config::OptionTable& table, const std::string& path,
                                      const std::vector<std::string>& overrides) {
  config::OptionValues values = config::loadOptions(table, path);  // the file alone: exit 1
  if (!overrides.empty()) checkOptions([&] { values = config::loadOptions(table, path, overrides); });
  return values;
}

std::string yamlQuoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace cort::app
