#pragma once
// YoloDetector: cort-detector's `onnx` backend. A user-supplied YOLO model in ONNX, run by
// OpenCV dnn: the image letterboxed into the model's input (aspect kept, padded grey 114),
// the output decoded, boxes mapped back to the image, then per-class non-maximum suppression,
// and the model's classes mapped to the configuration's.
//
// Output layouts (one output, batch 1; nc = the number of model classes):
//   v8: [1, 4 + nc, N]  YOLOv8 / YOLO11: per box cx, cy, w, h, then one score per class
//   v5: [1, N, 5 + nc]  YOLOv5: cx, cy, w, h, objectness, then class scores (score = obj x cls)
// Boxes are in the model's input pixels. `auto` tells them apart by which dimension is 4 + nc or
// 5 + nc; any other shape is an error naming it.
//
// No weights ship with CORT and none are downloaded: the model, and its class names (one per
// line), are the user's files.

#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "cort/detector/detector_backend.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::detector {

enum class YoloLayout { Auto, V8, V5 };

struct YoloOptions {
  std::string model;        // .onnx file
  std::string class_names;  // the model's class names, one per line, in output order
  // Model class -> configuration class; model classes not named here are not reported. Empty:
  // each model class to the configuration class of the same name (case-insensitive), if any.
  std::map<std::string, std::string> class_map;
  cv::Size input{640, 640};
  YoloLayout layout = YoloLayout::Auto;
  float score_threshold = 0.25f;
  float nms_threshold = 0.45f;
};

// Where the image went in the model's input: input = image x scale + (pad_x, pad_y).
struct Letterbox {
  double scale = 1.0, pad_x = 0.0, pad_y = 0.0;
};
// `image` resized into `input` keeping its aspect, centred, padded with grey 114.
Letterbox letterbox(const cv::Mat& image, cv::Size input, cv::Mat& out);

// A decoded box before suppression: input pixels, the model's class index.
struct YoloCandidate {
  cv::Rect2d box;
  int model_class = 0;
  float score = 0.0f;
};
// Decodes one output (CV_32F, 3 dimensions, batch 1) of `num_classes` classes; keeps the boxes
// scoring at least `score_threshold`. Throws std::invalid_argument naming the shape when it is
// neither layout (or not the one asked for).
std::vector<YoloCandidate> decodeYolo(const cv::Mat& output, int num_classes, YoloLayout layout, float score_threshold);

class YoloDetector : public DetectorBackend {
 public:
  // Reads the class names and the model (std::runtime_error naming the file that is missing or
  // unreadable), checks the class map against both (std::invalid_argument naming the class).
  YoloDetector(YoloOptions options, const ClassNames& classes);
  std::vector<Detection> detect(const cv::Mat& image) override;

 private:
  YoloOptions options_;
  std::vector<std::string> model_classes_;
  std::vector<int> to_class_;  // per model class: configuration class id, or -1
  cv::dnn::Net net_;
};

}  // namespace cort::detector
