#pragma once
// The YAML tree of a configuration, shared by the writer (toYaml) and the reader, which turns
// `groups` into its mapping form before a `--set groups.<name>...` override.

#include <yaml-cpp/yaml.h>

#include "cort/config/tracker_config_yaml.hpp"

namespace cort::config {

// Every key, in table order.
YAML::Node configNode(const CortConfig& config);

// `groups`: per-class or all when nothing else is needed (unless `mapping_form`), otherwise the
// mapping form: the groups in group order, each configured group with its classes, and every
// group with parameters of its own with them.
YAML::Node groupsNode(const TrackerConfig& config, bool mapping_form);

}  // namespace cort::config
