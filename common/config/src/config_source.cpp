#include <filesystem>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"

namespace cort::config {

CortConfig loadConfigOrPreset(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  if (std::filesystem::is_regular_file(name_or_path)) return loadConfig(name_or_path, overrides);
  if (const auto yaml = presetYaml(name_or_path)) return parseConfig(*yaml, "preset " + name_or_path, overrides);
  std::string known;
  for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError(name_or_path + ": no such configuration file or preset (presets: " + known + ")");
}

}  // namespace cort::config
