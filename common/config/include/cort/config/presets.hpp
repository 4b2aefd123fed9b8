#pragma once
// The configurations shipped in deploy/config/, compiled into the binaries by name.

#include <optional>
#include <string>
#include <vector>

namespace cort::config {

std::optional<std::string> presetYaml(const std::string& name);  // "default", "kitti", "mot", ...
std::vector<std::string> presetNames();

}  // namespace cort::config
