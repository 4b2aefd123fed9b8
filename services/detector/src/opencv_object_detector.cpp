#include "cort/detector/opencv_object_detector.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cort::detector {

OpenCvObjectDetector::OpenCvObjectDetector(OpenCvObjectOptions options, const ClassNames& classes)
    : options_(std::move(options)) {
  const auto id = classes.find(options_.class_name);
  if (!id) throw std::invalid_argument("class '" + options_.class_name + "' is not one of the configuration's classes");
  class_id_ = *id;
  if (!(options_.scale_step > 1.0 && options_.scale_step <= 2.0))
    throw std::invalid_argument("the pyramid scale step must be in (1, 2]");
  if (options_.min_neighbors < 0 || options_.min_neighbors > 100)
    throw std::invalid_argument("min_neighbors must be in [0, 100]");
  if (options_.kind == OpenCvObjectOptions::Kind::Hog) {
    hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  } else {
    bool loaded = false;
    try {
      loaded = cascade_.load(options_.cascade);
    } catch (const cv::Exception&) {
    }
    if (!loaded || cascade_.empty()) throw std::runtime_error(options_.cascade + ": not a cascade file OpenCV can load");
  }
}

std::vector<Detection> OpenCvObjectDetector::detect(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("an image must be 8-bit BGR");
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  if (options_.kind == OpenCvObjectOptions::Kind::Hog) {
    hog_.detectMultiScale(image, found, weights, 0, cv::Size(8, 8), cv::Size(), options_.scale_step, 2.0);
  } else {
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::equalizeHist(grey, grey);
    cascade_.detectMultiScale(grey, found, options_.scale_step, options_.min_neighbors);
  }
  std::vector<Detection> detections;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const cv::Rect r = found[i] & cv::Rect(0, 0, image.cols, image.rows);
    if (r.empty()) continue;
    Detection d;
    d.class_id = class_id_;
    d.score = i < weights.size() ? static_cast<float>(1.0 / (1.0 + std::exp(-weights[i]))) : 1.0f;
    d.box = Box{static_cast<double>(r.x), static_cast<double>(r.y), static_cast<double>(r.x + r.width),
                static_cast<double>(r.y + r.height)};
    detections.push_back(d);
  }
  return detections;
}

}  // namespace cort::detector
