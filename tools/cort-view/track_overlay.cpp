#include "track_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

namespace cort::tools {

TrackOverlay::TrackOverlay(int trail) : trail_(std::max(0, trail)) {}

cv::Scalar TrackOverlay::colourOf(std::int64_t id) {
  const double hue = std::fmod(static_cast<double>(id) * 0.6180339887498949, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 220, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

void TrackOverlay::draw(cv::Mat& image, std::int64_t frame, const std::vector<io::TrackedBox>& rows) {
  const int thickness = std::max(1, image.rows / 240);
  for (const io::TrackedBox& row : rows) {
    if (!std::isfinite(row.box.x1) || !std::isfinite(row.box.y1) || !std::isfinite(row.box.x2) ||
        !std::isfinite(row.box.y2))
      continue;
    const cv::Scalar colour = colourOf(row.id);
    const cv::Point p1(cvRound(row.box.x1), cvRound(row.box.y1)), p2(cvRound(row.box.x2), cvRound(row.box.y2));
    if (trail_ > 0) {
      Trail& t = trails_[row.id];
      t.points.emplace_back((p1.x + p2.x) / 2, p2.y);
      while (static_cast<int>(t.points.size()) > trail_) t.points.pop_front();
      t.last_frame = frame;
      for (std::size_t i = 1; i < t.points.size(); ++i) cv::line(image, t.points[i - 1], t.points[i], colour, thickness);
    }
    cv::rectangle(image, p1, p2, colour, thickness);
    const std::string label = std::to_string(row.id) + (row.type.empty() ? "" : " " + row.type);
    int baseline = 0;
    const double scale = std::max(0.35, image.rows / 900.0);
    const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    const cv::Point origin(p1.x, std::max(text.height + 2, p1.y - 2));
    cv::rectangle(image, {origin.x, origin.y - text.height - 2}, {origin.x + text.width + 2, origin.y + baseline},
                  colour, cv::FILLED);
    cv::putText(image, label, {origin.x + 1, origin.y - 1}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  // Trails of identities gone for longer than a trail's length are forgotten: bounded memory.
  for (auto it = trails_.begin(); it != trails_.end();)
    it = frame - it->second.last_frame > trail_ ? trails_.erase(it) : std::next(it);
}

}  // namespace cort::tools
