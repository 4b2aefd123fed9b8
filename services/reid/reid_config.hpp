#pragma once
// cort-reid's YAML configuration (config::reidOptionTable(), documented in
// deploy/config/README.md) turned into ReidNodeOptions: the embedding backend and its options,
// and the images reader. DDS options, --frames and the stream bounds stay the command line's.

#include "cort/config/option_table.hpp"
#include "cort/reid/embedding_selection.hpp"
#include "reid_node.hpp"

namespace cort::reid {

// Sets the configured fields of `options`. Throws config::ConfigError for backend onnx without
// onnx.model, and for limits.max_per_class, which cort-reid cannot apply yet (see
// services/README.md).
void applyReidConfig(const config::OptionValues& values, ReidNodeOptions& options);

// limits.max_per_class, as selectForEmbedding takes it.
ClassEmbeddingLimits embeddingLimits(const config::OptionValues& values);

}  // namespace cort::reid
