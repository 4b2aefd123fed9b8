#pragma once
// The embedder a cort-reid configuration names (`backend`), with its options.

#include <memory>
#include <string>

#include "cort/reid/embedder.hpp"
#include "cort/reid/hsv_stripe_embedder.hpp"
#include "cort/reid/onnx_embedder.hpp"

namespace cort::reid {

struct EmbedderOptions {
  std::string backend = "hsv-stripes";  // or "onnx"
  HsvStripeOptions hsv;
  OnnxEmbedderOptions onnx;
};

// Throws std::invalid_argument for an unknown backend or bad options, and what OnnxEmbedder
// throws for its model.
std::unique_ptr<Embedder> makeEmbedder(const EmbedderOptions& options);

}  // namespace cort::reid
