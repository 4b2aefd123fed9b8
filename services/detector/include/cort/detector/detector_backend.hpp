#pragma once
// DetectorBackend: what cort-detector runs on each image. One implementation per backend:
// motion (MotionDetector), onnx (YoloDetector), hog and cascade (OpenCvObjectDetector).

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cort/tracker/class_names.hpp"
#include "cort/tracker/detection.hpp"

namespace cort::detector {

class DetectorBackend {
 public:
  virtual ~DetectorBackend() = default;
  // The detections of one BGR 8-bit image, class ids of the configuration's classes. Throws
  // std::invalid_argument for an image the backend cannot take (naming why).
  virtual std::vector<Detection> detect(const cv::Mat& image) = 0;
};

}  // namespace cort::detector
