#include "cort/detector/motion_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace cort::detector {

namespace {

void checkKernel(int size, const char* name) {
  if (size < 1 || size % 2 == 0 || size > 99)
    throw std::invalid_argument(std::string("motion.") + name + " must be an odd number in [1, 99], not " +
                                std::to_string(size));
}

}  // namespace

MotionDetector::MotionDetector(MotionDetectorOptions options, const ClassNames& classes)
    : options_(std::move(options)) {
  if (options_.history < 1) throw std::invalid_argument("motion.history must be at least 1");
  if (!(options_.var_threshold > 0) || !std::isfinite(options_.var_threshold))
    throw std::invalid_argument("motion.var_threshold must be a positive number");
  checkKernel(options_.open_size, "open_size");
  checkKernel(options_.close_size, "close_size");
  if (!(options_.min_area >= 0) || !std::isfinite(options_.min_area))
    throw std::invalid_argument("motion.min_area must be a number >= 0");
  if (!(options_.max_area_fraction > 0 && options_.max_area_fraction <= 1))
    throw std::invalid_argument("motion.max_area_fraction must be in (0, 1]");
  if (options_.rules.empty()) throw std::invalid_argument("motion.rules: no shape rule, so no class for any box");
  for (const ShapeRule& rule : options_.rules) {
    const auto id = classes.find(rule.class_name);
    if (!id)
      throw std::invalid_argument("motion.rules: class '" + rule.class_name + "' is not one of the configuration's classes");
    if (!(rule.min_aspect >= 0) || !(rule.max_aspect > rule.min_aspect))
      throw std::invalid_argument("motion.rules: class '" + rule.class_name + "' needs 0 <= min_aspect < max_aspect");
    rule_classes_.push_back(*id);
  }
  subtractor_ = cv::createBackgroundSubtractorMOG2(options_.history, options_.var_threshold, false);
  open_kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, {options_.open_size, options_.open_size});
  close_kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, {options_.close_size, options_.close_size});
}

std::vector<Detection> MotionDetector::detect(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("motion detector: an image must be 8-bit with 1 or 3 channels");
  if (size_.area() == 0) size_ = image.size();
  if (image.size() != size_)
    throw std::invalid_argument("motion detector: image of " + std::to_string(image.cols) + "x" +
                                std::to_string(image.rows) + " after " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height) + " ones: a stream's images keep one size");
  cv::Mat mask;
  subtractor_->apply(image, mask);
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, open_kernel_);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, close_kernel_);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const double max_area = options_.max_area_fraction * static_cast<double>(image.total());
  std::vector<Detection> detections;
  for (const auto& contour : contours) {
    const cv::Rect r = cv::boundingRect(contour);
    const double area = static_cast<double>(r.area());
    if (area < options_.min_area || area > max_area || r.width == 0) continue;
    const double aspect = static_cast<double>(r.height) / r.width;
    const auto rule = std::find_if(options_.rules.begin(), options_.rules.end(), [&](const ShapeRule& s) {
      return aspect >= s.min_aspect && aspect < s.max_aspect;
    });
    if (rule == options_.rules.end()) continue;
    const double fill = std::clamp(cv::contourArea(contour) / area, 0.0, 1.0);
    Detection d;
    d.class_id = rule_classes_[static_cast<std::size_t>(rule - options_.rules.begin())];
    d.score = static_cast<float>(0.5 + 0.5 * fill);
    d.box = Box{static_cast<double>(r.x), static_cast<double>(r.y), static_cast<double>(r.x + r.width),
                static_cast<double>(r.y + r.height)};
    detections.push_back(d);
  }
  return detections;
}

}  // namespace cort::detector
