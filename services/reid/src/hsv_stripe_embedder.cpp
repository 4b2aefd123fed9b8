#include "cort/reid/hsv_stripe_embedder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace cort::reid {

HsvStripeEmbedder::HsvStripeEmbedder(HsvStripeOptions options) : options_(options) {
  for (const auto& [name, v] : {std::pair{"stripes", options.stripes}, std::pair{"hue_bins", options.hue_bins},
                                std::pair{"value_bins", options.value_bins}})
    if (v < 1 || v > 64) throw std::invalid_argument(std::string("hsv: ") + name + " must be in [1, 64]");
  if (options.min_saturation < 0 || options.min_saturation > 255 || options.min_value < 0 || options.min_value > 255)
    throw std::invalid_argument("hsv: min_saturation and min_value must be in [0, 255]");
  dimension_ = options.stripes * (options.hue_bins + 1 + options.value_bins);
}

std::vector<float> HsvStripeEmbedder::embed(const cv::Mat& image, const Box& box) const {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("hsv: an image must be 8-bit BGR");
  std::vector<float> v(static_cast<std::size_t>(dimension_), 0.0f);
  const cv::Rect rect = pixelRect(box, image.size());
  if (rect.empty()) {
    std::fill(v.begin(), v.end(), 1.0f / std::sqrt(static_cast<float>(dimension_)));
    return v;
  }
  cv::Mat hsv;
  cv::cvtColor(image(rect), hsv, cv::COLOR_BGR2HSV);
  const int per_stripe = options_.hue_bins + 1 + options_.value_bins;
  for (int s = 0; s < options_.stripes; ++s) {
    const int top = hsv.rows * s / options_.stripes, bottom = hsv.rows * (s + 1) / options_.stripes;
    float* bins = v.data() + s * per_stripe;
    int pixels = 0;
    for (int y = top; y < bottom; ++y) {
      const cv::Vec3b* row = hsv.ptr<cv::Vec3b>(y);
      for (int x = 0; x < hsv.cols; ++x, ++pixels) {
        const int h = row[x][0], sat = row[x][1], val = row[x][2];
        if (sat < options_.min_saturation || val < options_.min_value) bins[options_.hue_bins] += 1.0f;
        else bins[std::min(options_.hue_bins - 1, h * options_.hue_bins / 180)] += 1.0f;
        bins[options_.hue_bins + 1 + std::min(options_.value_bins - 1, val * options_.value_bins / 256)] += 1.0f;
      }
    }
    if (pixels > 0)
      for (int k = 0; k < per_stripe; ++k) bins[k] /= static_cast<float>(pixels);
  }
  double norm2 = 0.0;
  for (const float x : v) norm2 += static_cast<double>(x) * x;
  const float inv = norm2 > 0 ? static_cast<float>(1.0 / std::sqrt(norm2)) : 0.0f;
  for (float& x : v) x *= inv;
  return v;
}

void HsvStripeEmbedder::embed(const cv::Mat& image, const std::vector<Box>& boxes, cv::Mat& out) {
  out.create(static_cast<int>(boxes.size()), dimension_, CV_32F);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::vector<float> v = embed(image, boxes[i]);
    std::copy(v.begin(), v.end(), out.ptr<float>(static_cast<int>(i)));
  }
}

}  // namespace cort::reid
