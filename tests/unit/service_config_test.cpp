// cort-detector's and cort-reid's YAML configurations (their key tables, option_table.hpp): the
// tables' defaults are the options structs' defaults, errors name FILE:LINE and the key,
// --set overrides apply on top, --print-config's YAML reads back to itself, and the shipped
// samples (deploy/config/detector, deploy/config/reid) load into the services' options.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/config/presets.hpp"
#include "cort/config/service_option_tables.hpp"
#include "detector_config.hpp"
#include "integration/run_command.hpp"
#include "reid_config.hpp"
#include "support/thrown_message.hpp"

namespace cort::config {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigDir = fs::path(CORT_SOURCE_DIR) / "deploy" / "config";

std::string errorOf(const OptionTable& table, const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return cort::testing::thrownMessage<ConfigError>([&] { (void)parseOptions(table, yaml, "f.yaml", overrides); });
}

// What applying `yaml` (read against `table`) to a default `Options` throws, or "".
template <typename Options, typename Apply>
std::string applyError(const OptionTable& table, const std::string& yaml, Apply apply) {
  Options o;
  try {
    apply(parseOptions(table, yaml, "f.yaml"), o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DetectorConfig, TheTablesDefaultsAreTheOptionsDefaults) {
  detector::DetectorNodeOptions o;
  detector::applyDetectorConfig(detectorOptionTable().defaults(), o);
  const detector::DetectorNodeOptions d;
  EXPECT_EQ(o.classes.names(), loadConfigOrPreset("kitti").tracker.classes);
  EXPECT_EQ(o.backend, d.backend);
  EXPECT_EQ(o.motion.history, d.motion.history);
  EXPECT_EQ(o.motion.var_threshold, d.motion.var_threshold);
  EXPECT_EQ(o.motion.open_size, d.motion.open_size);
  EXPECT_EQ(o.motion.close_size, d.motion.close_size);
  EXPECT_EQ(o.motion.min_area, d.motion.min_area);
  EXPECT_EQ(o.motion.max_area_fraction, d.motion.max_area_fraction);
  ASSERT_EQ(o.motion.rules.size(), d.motion.rules.size());
  for (std::size_t i = 0; i < d.motion.rules.size(); ++i) {
    EXPECT_EQ(o.motion.rules[i].class_name, d.motion.rules[i].class_name);
    EXPECT_EQ(o.motion.rules[i].min_aspect, d.motion.rules[i].min_aspect);
    EXPECT_EQ(o.motion.rules[i].max_aspect, d.motion.rules[i].max_aspect);
  }
  EXPECT_EQ(o.onnx.model, d.onnx.model);
  EXPECT_EQ(o.onnx.class_names, d.onnx.class_names);
  EXPECT_EQ(o.onnx.class_map, d.onnx.class_map);
  EXPECT_EQ(o.onnx.input, d.onnx.input);
  EXPECT_EQ(o.onnx.layout, d.onnx.layout);
  EXPECT_EQ(o.onnx.score_threshold, d.onnx.score_threshold);
  EXPECT_EQ(o.onnx.nms_threshold, d.onnx.nms_threshold);
  EXPECT_EQ(o.classic.class_name, d.classic.class_name);
  EXPECT_EQ(o.classic.scale_step, d.classic.scale_step);
  EXPECT_EQ(o.classic.min_neighbors, d.classic.min_neighbors);
  EXPECT_EQ(o.publish_images, d.publish_images);
  EXPECT_EQ(o.image_encoding, d.image_encoding);
  EXPECT_EQ(o.image_reliability, d.image_reliability);
}

TEST(ReidConfig, TheTablesDefaultsAreTheOptionsDefaults) {
  reid::ReidNodeOptions o;
  reid::applyReidConfig(reidOptionTable().defaults(), o);
  const reid::ReidNodeOptions d;
  EXPECT_EQ(o.embedder.backend, d.embedder.backend);
  EXPECT_EQ(o.embedder.hsv.stripes, d.embedder.hsv.stripes);
  EXPECT_EQ(o.embedder.hsv.hue_bins, d.embedder.hsv.hue_bins);
  EXPECT_EQ(o.embedder.hsv.value_bins, d.embedder.hsv.value_bins);
  EXPECT_EQ(o.embedder.hsv.min_saturation, d.embedder.hsv.min_saturation);
  EXPECT_EQ(o.embedder.hsv.min_value, d.embedder.hsv.min_value);
  EXPECT_EQ(o.embedder.onnx.model, d.embedder.onnx.model);
  EXPECT_EQ(o.embedder.onnx.input, d.embedder.onnx.input);
  EXPECT_EQ(o.embedder.onnx.mean, d.embedder.onnx.mean);
  EXPECT_EQ(o.embedder.onnx.std, d.embedder.onnx.std);
  EXPECT_EQ(o.embedder.onnx.rgb, d.embedder.onnx.rgb);
  EXPECT_EQ(o.embedder.onnx.batch, d.embedder.onnx.batch);
  EXPECT_EQ(o.image_reliability, d.image_reliability);
}

TEST(DetectorConfig, ErrorsNameTheFileLineAndKey) {
  const OptionTable& t = detectorOptionTable();
  EXPECT_EQ(errorOf(t, "backend: motion\nmotion:\n  histroy: 5\n"),
            "f.yaml:3: unknown key 'motion.histroy' (known: history, var_threshold, open_size, close_size, min_area, "
            "max_area_fraction, pedestrian_min_aspect, cyclist_min_aspect)");
  EXPECT_EQ(errorOf(t, "backend: yolo\n"), "f.yaml:1: 'backend' is 'yolo'; expected one of motion, onnx, hog, cascade");
  EXPECT_EQ(errorOf(t, "onnx:\n  input_size: [4, 640]\n"), "f.yaml:2: onnx.input_size[0] must be in [8, 8192]");
  EXPECT_EQ(errorOf(t, "onnx:\n  input_size: 640\n"), "f.yaml:2: 'onnx.input_size' must be a list of 2 integers");
  EXPECT_EQ(errorOf(t, "onnx:\n  class_map: {person: }\n"), "f.yaml:2: 'onnx.class_map.person' must be a non-empty name");
  EXPECT_EQ(errorOf(t, "onnx: 3\n"), "f.yaml:1: 'onnx' must be a mapping");
  EXPECT_EQ(errorOf(t, "colour: red\n"),
            "f.yaml:1: unknown key 'colour' (known: classes, backend, motion, onnx, hog, cascade, images)");
  EXPECT_EQ(errorOf(t, "motion:\n  history: 5\nmotion:\n  history: 6\n"),
            "f.yaml:3: duplicate key 'motion' (first at line 1)");
  EXPECT_EQ(errorOf(t, "", {"onnx.nms_iou=0"}), "--set onnx.nms_iou=0: f.yaml: onnx.nms_iou must be in [0.01, 1]");
  const auto applied = [&](const std::string& yaml) {
    return applyError<detector::DetectorNodeOptions>(t, yaml, detector::applyDetectorConfig);
  };
  EXPECT_EQ(applied("backend: onnx\n"), "backend onnx needs onnx.model and onnx.class_names (--model, --model-classes)");
  EXPECT_EQ(applied("backend: cascade\n"), "backend cascade needs cascade.file (--cascade FILE)");
  EXPECT_NE(applied("motion: {cyclist_min_aspect: 2}\n").find("must be below motion.pedestrian_min_aspect"),
            std::string::npos);
  EXPECT_NE(applied("classes: nowhere\n").find("nowhere: no such configuration file or preset"), std::string::npos);
}

TEST(ReidConfig, ErrorsNameTheFileLineAndKey) {
  const OptionTable& t = reidOptionTable();
  EXPECT_EQ(errorOf(t, "onnx:\n  mean: [0.5, 0.5]\n"), "f.yaml:2: 'onnx.mean' must be a list of 3 numbers");
  EXPECT_EQ(errorOf(t, "onnx:\n  std: [0.5,\n        0, 0.5]\n"), "f.yaml:3: onnx.std[1] must be > 0");
  EXPECT_EQ(errorOf(t, "limits:\n  max_per_class: {Car: -1}\n"), "f.yaml:2: limits.max_per_class.Car must be >= 0");
  EXPECT_EQ(errorOf(t, "limits:\n  max_per_class: [Car]\n"),
            "f.yaml:2: 'limits.max_per_class' must be a mapping of names to integers");
  EXPECT_EQ(errorOf(t, "hsv: {stripes: 65}\n"), "f.yaml:1: hsv.stripes must be in [1, 64]");
  const auto applied = [&](const std::string& yaml) {
    return applyError<reid::ReidNodeOptions>(t, yaml, reid::applyReidConfig);
  };
  EXPECT_EQ(applied("backend: onnx\n"), "backend onnx needs onnx.model");
  EXPECT_EQ(applied("limits: {max_per_class: {Pedestrian: 4}}\n"), "");  // applied (reid_limits_test)
  // What it is applied as (selectForEmbedding's limits):
  EXPECT_EQ(reid::embeddingLimits(parseOptions(t, "limits: {max_per_class: {Pedestrian: 4, Car: 0}}\n", "f.yaml")),
            (reid::ClassEmbeddingLimits{{"Car", 0}, {"Pedestrian", 4}}));
}

TEST(ServiceConfig, OverridesApplyOnTopAndPrintConfigReadsBackToItself) {
  for (const OptionTable* t : {&detectorOptionTable(), &reidOptionTable()}) {
    std::vector<std::string> overrides;
    if (t == &detectorOptionTable()) {
      overrides = {"backend=onnx", "onnx.model=\"my model.onnx\"", "onnx.class_map={person: Pedestrian, car: Car}",
                   "onnx.input_size=[320, 256]", "images.publish=true", "motion.min_area=12.5"};
    } else {
      overrides = {"backend=onnx", "onnx.model=osnet.onnx", "onnx.mean=[0.5, 0, 1]", "onnx.rgb=false",
                   "limits.max_per_class={Pedestrian: 3}"};
    }
    const OptionValues v = parseOptions(*t, "backend: " + textOption(t->defaults(), "backend") + "\n", "f.yaml", overrides);
    EXPECT_EQ(textOption(v, "backend"), "onnx");
    const std::string yaml = optionsYaml(*t, v);
    EXPECT_EQ(optionsYaml(*t, parseOptions(*t, yaml, "printed")), yaml) << yaml;
    EXPECT_EQ(parseOptions(*t, yaml, "printed"), v) << yaml;
  }
  const OptionValues d = parseOptions(detectorOptionTable(), "", "f.yaml", {"onnx.class_map={person: Pedestrian}"});
  EXPECT_EQ(nameMapOption(d, "onnx.class_map"), (std::map<std::string, std::string>{{"person", "Pedestrian"}}));
  EXPECT_EQ(optionsYaml(reidOptionTable(), reidOptionTable().defaults()).substr(0, 20), "backend: hsv-stripes");
}

TEST(ServiceConfig, TheSamplesLoadIntoTheServicesOptions) {
  std::size_t detector_samples = 0, reid_samples = 0;
  for (const auto& entry : fs::directory_iterator(kConfigDir / "detector")) {
    detector::DetectorNodeOptions o;
    EXPECT_NO_THROW(detector::applyDetectorConfig(loadOptions(detectorOptionTable(), entry.path().string()), o))
        << entry.path();
    ++detector_samples;
  }
  for (const auto& entry : fs::directory_iterator(kConfigDir / "reid")) {
    reid::ReidNodeOptions o;
    EXPECT_NO_THROW(reid::applyReidConfig(loadOptions(reidOptionTable(), entry.path().string()), o)) << entry.path();
    ++reid_samples;
  }
  EXPECT_GE(detector_samples, 3u);
  EXPECT_GE(reid_samples, 2u);
  detector::DetectorNodeOptions yolo;
  detector::applyDetectorConfig(loadOptions(detectorOptionTable(), (kConfigDir / "detector" / "yolov8.yaml").string()), yolo);
  EXPECT_EQ(yolo.backend, "onnx");
  EXPECT_EQ(yolo.onnx.layout, detector::YoloLayout::V8);
  EXPECT_EQ(yolo.onnx.class_map.at("person"), "Pedestrian");
  reid::ReidNodeOptions osnet;
  reid::applyReidConfig(loadOptions(reidOptionTable(), (kConfigDir / "reid" / "osnet.yaml").string()), osnet);
  EXPECT_EQ(osnet.embedder.backend, "onnx");
  EXPECT_EQ(osnet.embedder.onnx.input, cv::Size(128, 256));
  EXPECT_EQ(osnet.embedder.onnx.model, "models/osnet_x0_25.onnx");
}

}  // namespace
}  // namespace cort::config
