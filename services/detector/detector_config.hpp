#pragma once
// cort-detector's YAML configuration (config::detectorOptionTable(), documented in
// deploy/config/README.md) turned into DetectorNodeOptions: the class table, the backend and its
// options, and image publishing. The source, stream, rate and DDS options stay the command line's.

#include "cort/config/option_table.hpp"
#include "detector_node.hpp"

namespace cort::detector {

// Sets the configured fields of `options`. Throws config::ConfigError for a backend that lacks
// its file keys (onnx.model and onnx.class_names, cascade.file) and for a `classes`
// configuration that cannot be loaded.
void applyDetectorConfig(const config::OptionValues& values, DetectorNodeOptions& options);

}  // namespace cort::detector
