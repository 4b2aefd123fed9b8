#include "detector_config.hpp"

#include "cort/config/tracker_config_yaml.hpp"

namespace cort::detector {

void applyDetectorConfig(const config::OptionValues& v, DetectorNodeOptions& o) {
  using namespace config;
  o.classes = ClassNames(loadConfigOrPreset(textOption(v, "classes")).tracker.classes);
  o.backend = textOption(v, "backend");

  o.motion.history = intOption(v, "motion.history");
  o.motion.var_threshold = numberOption(v, "motion.var_threshold");
  o.motion.open_size = intOption(v, "motion.open_size");
  o.motion.close_size = intOption(v, "motion.close_size");
  o.motion.min_area = numberOption(v, "motion.min_area");
  o.motion.max_area_fraction = numberOption(v, "motion.max_area_fraction");
  const double pedestrian = numberOption(v, "motion.pedestrian_min_aspect");
  const double cyclist = numberOption(v, "motion.cyclist_min_aspect");
  if (!(cyclist < pedestrian))
    throw ConfigError("motion.cyclist_min_aspect (" + std::to_string(cyclist) +
                      ") must be below motion.pedestrian_min_aspect (" + std::to_string(pedestrian) + ")");
  o.motion.rules = {{"Pedestrian", pedestrian, 1e9}, {"Cyclist", cyclist, pedestrian}, {"Car", 0.0, cyclist}};

  o.onnx.model = textOption(v, "onnx.model");
  o.onnx.class_names = textOption(v, "onnx.class_names");
  o.onnx.class_map = nameMapOption(v, "onnx.class_map");
  const std::vector<double>& input = numbersOption(v, "onnx.input_size");
  o.onnx.input = {static_cast<int>(input[0]), static_cast<int>(input[1])};
  const std::string& layout = textOption(v, "onnx.layout");
  o.onnx.layout = layout == "v8" ? YoloLayout::V8 : layout == "v5" ? YoloLayout::V5 : YoloLayout::Auto;
  o.onnx.score_threshold = static_cast<float>(numberOption(v, "onnx.conf_threshold"));
  o.onnx.nms_threshold = static_cast<float>(numberOption(v, "onnx.nms_iou"));

  const bool cascade = o.backend == "cascade";
  o.classic.cascade = textOption(v, "cascade.file");
  o.classic.class_name = textOption(v, cascade ? "cascade.class" : "hog.class");
  o.classic.scale_step = numberOption(v, cascade ? "cascade.scale_step" : "hog.scale_step");
  o.classic.min_neighbors = intOption(v, "cascade.min_neighbors");

  o.publish_images = boolOption(v, "images.publish");
  o.image_encoding = vision::parseImageEncoding(textOption(v, "images.encoding"));
  o.image_reliability =
      textOption(v, "images.reliability") == "best-effort" ? dds::Reliability::BestEffort : dds::Reliability::Reliable;

  if (o.backend == "onnx" && (o.onnx.model.empty() || o.onnx.class_names.empty()))
    throw ConfigError("backend onnx needs onnx.model and onnx.class_names (--model, --model-classes)");
  if (cascade && o.classic.cascade.empty()) throw ConfigError("backend cascade needs cascade.file (--cascade FILE)");
}

}  // namespace cort::detector
