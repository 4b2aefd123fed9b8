#include "ping_payload.hpp"

namespace cort::tools {

PingTimes timesOf(const app::LatencyHistogram& h) {
  return {h.percentile(50), h.percentile(99), h.max(), h.mean()};
}

cv::Mat pingImage(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    auto* row = image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < width; ++x)
      row[x] = cv::Vec3b(static_cast<uchar>(60 + 120 * x / width), static_cast<uchar>(40 + 160 * y / height),
                         static_cast<uchar>(100 + 60 * (x + y) / (width + height)));
  }
  cv::RNG rng(7);
  for (int i = 0; i < 12; ++i) {
    const int w = width / 12 + static_cast<int>(rng.uniform(0, width / 8));
    const int h = height / 8 + static_cast<int>(rng.uniform(0, height / 4));
    const cv::Rect box(rng.uniform(0, width - w), rng.uniform(0, height - h), w, h);
    image(box).setTo(cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)));
  }
  cv::Mat noise(image.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(6));
  cv::Mat noisy;
  cv::add(image, noise, noisy, cv::noArray(), CV_8UC3);
  return noisy;
}

}  // namespace cort::tools
