#include "cort/reid/make_embedder.hpp"

#include <stdexcept>

namespace cort::reid {

std::unique_ptr<Embedder> makeEmbedder(const EmbedderOptions& options) {
  if (options.backend == "hsv-stripes") return std::make_unique<HsvStripeEmbedder>(options.hsv);
  if (options.backend == "onnx") return std::make_unique<OnnxEmbedder>(options.onnx);
  throw std::invalid_argument("re-ID backend '" + options.backend + "' is unknown (known: hsv-stripes, onnx)");
}

}  // namespace cort::reid
