#include "cort/app/config_search.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"

namespace cort::app {

namespace fs = std::filesystem;

ConfigKind trackerConfigKind() { return {"CORT_CONFIG", "tracker.yaml", "", config::presetNames()}; }
ConfigKind detectorConfigKind() { return {"CORT_DETECTOR_CONFIG", "detector.yaml", "detector", config::presetNames()}; }
ConfigKind reidConfigKind() { return {"CORT_REID_CONFIG", "reid.yaml", "reid", {}}; }

std::string configDirectory() {
  const char* dir = std::getenv("CORT_CONFIG_DIR");
  if (dir != nullptr && *dir != '\0') return dir;
  return CORT_INSTALL_CONFIG_DIR;  // compiled in by common/CMakeLists.txt from GNUInstallDirs
}

namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

bool hasYamlExtension(const fs::path& p) { return p.extension() == ".yaml" || p.extension() == ".yml"; }

// A name given on the command line or in the variable: a file, the directory's file, or a preset.
ConfigLocation resolveName(const std::string& name, const std::string& origin, const ConfigKind& kind) {
  std::vector<std::string> tried;
  if (fs::is_regular_file(name)) return {name, "", origin};
  tried.push_back("no file " + name);
  const fs::path given(name);
  if (given.is_relative() && !name.empty()) {
    const fs::path folder = kind.folder.empty() ? fs::path(configDirectory()) : fs::path(configDirectory()) / kind.folder;
    std::vector<fs::path> candidates{folder / given};
    if (!hasYamlExtension(given)) candidates.push_back(folder / (name + ".yaml"));
    for (const fs::path& c : candidates) {
      if (fs::is_regular_file(c)) return {c.string(), "", origin};
      tried.push_back("no file " + c.string());
    }
  }
  if (std::find(kind.presets.begin(), kind.presets.end(), name) != kind.presets.end()) return {"", name, origin};
  tried.push_back(kind.presets.empty() ? "no presets for this kind" : "no preset of that name (presets: " + joinNames(kind.presets) + ")");
  throw config::ConfigError(name + " (from " + origin + "): no such configuration file or preset: tried " + joinNames(tried));
}

}  // namespace

std::string searchOrderHelp(const ConfigKind& kind) {
  return "; without -c: $" + kind.variable + ", then " + (fs::path(configDirectory()) / kind.default_file).string() +
         " (docs/operating.md)";
}

ConfigLocation locateConfig(const std::string& flag, const ConfigKind& kind) {
  if (!flag.empty()) return resolveName(flag, "-c", kind);
  const char* value = std::getenv(kind.variable.c_str());
  if (value != nullptr && *value != '\0') return resolveName(value, "$" + kind.variable, kind);
  const fs::path file = fs::path(configDirectory()) / kind.default_file;
  if (fs::is_regular_file(file)) return {file.string(), "", file.string()};
  return {};
}

}  // namespace cort::app
