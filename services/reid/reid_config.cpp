#include "reid_config.hpp"

namespace cort::reid {

void applyReidConfig(const config::OptionValues& v, ReidNodeOptions& o) {
  using namespace config;
  EmbedderOptions& e = o.embedder;
  e.backend = textOption(v, "backend");
  e.hsv.stripes = intOption(v, "hsv.stripes");
  e.hsv.hue_bins = intOption(v, "hsv.hue_bins");
  e.hsv.value_bins = intOption(v, "hsv.value_bins");
  e.hsv.min_saturation = intOption(v, "hsv.min_saturation");
  e.hsv.min_value = intOption(v, "hsv.min_value");
  e.onnx.model = textOption(v, "onnx.model");
  const std::vector<double>& input = numbersOption(v, "onnx.input_size");
  e.onnx.input = {static_cast<int>(input[0]), static_cast<int>(input[1])};
  const std::vector<double>& mean = numbersOption(v, "onnx.mean");
  const std::vector<double>& std = numbersOption(v, "onnx.std");
  for (std::size_t c = 0; c < 3; ++c) e.onnx.mean[c] = mean[c], e.onnx.std[c] = std[c];
  e.onnx.rgb = boolOption(v, "onnx.rgb");
  e.onnx.batch = intOption(v, "onnx.batch");
  o.image_reliability =
      textOption(v, "images.reliability") == "best-effort" ? dds::Reliability::BestEffort : dds::Reliability::Reliable;
  if (e.backend == "onnx" && e.onnx.model.empty()) throw ConfigError("backend onnx needs onnx.model");
  o.mode = textOption(v, "mode") == "lazy" ? ReidMode::Lazy : ReidMode::Eager;
  o.limits = embeddingLimits(v);
}

ClassEmbeddingLimits embeddingLimits(const config::OptionValues& v) {
  ClassEmbeddingLimits limits;
  for (const auto& [name, n] : config::countsOption(v, "limits.max_per_class")) limits[name] = static_cast<std::size_t>(n);
  return limits;
}

}  // namespace cort::reid
