#include "cort/synth/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "cort/synth/synthetic_scene.hpp"
#include "portable_random.hpp"

namespace cort::synth {

namespace {

constexpr double kHorizonFraction = 0.4;     // as the scene's motion model: far objects stand here
constexpr std::uint32_t kAppearanceStream = 101;  // apart from synthetic_scene.cpp's streams

enum class Pattern { HorizontalStripes, VerticalStripes, Checks, Diagonal };

// An identity's look: two colours and a pattern, from (seed, id) alone.
struct Appearance {
  cv::Vec3b first, second;
  Pattern pattern = Pattern::HorizontalStripes;
  int period = 8;
};

cv::Vec3b bgrOf(double hue, double saturation, double value) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, saturation, value));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

Appearance appearanceOf(std::uint32_t seed, std::int64_t id) {
  detail::PortableRandom random(seed ^ static_cast<std::uint32_t>(id * 2654435761u), kAppearanceStream);
  Appearance a;
  const int hue = random.uniformInt(0, 179);  // OpenCV's 8-bit hue is 0..179
  const int other_hue = (hue + random.uniformInt(40, 140)) % 180;
  a.first = bgrOf(hue, random.uniformInt(140, 255), random.uniformInt(120, 235));
  a.second = bgrOf(other_hue, random.uniformInt(60, 255), random.uniformInt(60, 200));
  a.pattern = static_cast<Pattern>(random.uniformInt(0, 3));
  a.period = random.uniformInt(6, 18);
  return a;
}

bool firstColour(const Appearance& a, int x, int y) {
  const int p = a.period;
  switch (a.pattern) {
    case Pattern::HorizontalStripes: return (y / p) % 2 == 0;
    case Pattern::VerticalStripes: return (x / p) % 2 == 0;
    case Pattern::Checks: return ((x / p) + (y / p)) % 2 == 0;
    case Pattern::Diagonal: return ((x + y) / p) % 2 == 0;
  }
  return true;
}

// The outline of `shape` in a w x h box: `body` gets the identity's texture, `dark` (wheels)
// near-black; both belong to the object.
void drawOutline(ObjectShape shape, int w, int h, cv::Mat& body, cv::Mat& dark) {
  body = cv::Mat::zeros(h, w, CV_8U);
  dark = cv::Mat::zeros(h, w, CV_8U);
  const auto at = [&](double fx, double fy) { return cv::Point(cvRound(fx * (w - 1)), cvRound(fy * (h - 1))); };
  const auto len = [&](double f, int side) { return std::max(1, cvRound(f * side)); };
  switch (shape) {
    case ObjectShape::Vehicle: {
      cv::rectangle(body, at(0.0, 0.38), at(1.0, 0.82), 255, cv::FILLED);
      cv::rectangle(body, at(0.18, 0.04), at(0.80, 0.42), 255, cv::FILLED);
      const int r = len(0.17, std::min(h, w));
      cv::circle(dark, at(0.22, 0.82), r, 255, cv::FILLED);
      cv::circle(dark, at(0.78, 0.82), r, 255, cv::FILLED);
      break;
    }
    case ObjectShape::Person: {
      cv::circle(body, at(0.5, 0.09), std::max(1, std::min(len(0.09, h), len(0.3, w))), 255, cv::FILLED);
      cv::ellipse(body, at(0.5, 0.38), cv::Size(len(0.45, w), len(0.21, h)), 0, 0, 360, 255, cv::FILLED);
      cv::rectangle(body, at(0.22, 0.55), at(0.46, 1.0), 255, cv::FILLED);
      cv::rectangle(body, at(0.54, 0.55), at(0.78, 1.0), 255, cv::FILLED);
      break;
    }
    case ObjectShape::Cyclist: {
      const int r = len(0.2, std::min(h, w));
      cv::circle(dark, at(0.22, 0.8), r, 255, std::max(1, r / 4));
      cv::circle(dark, at(0.78, 0.8), r, 255, std::max(1, r / 4));
      cv::line(dark, at(0.22, 0.8), at(0.5, 0.6), 255, std::max(1, r / 5));
      cv::line(dark, at(0.78, 0.8), at(0.5, 0.6), 255, std::max(1, r / 5));
      cv::circle(body, at(0.5, 0.09), std::max(1, std::min(len(0.09, h), len(0.25, w))), 255, cv::FILLED);
      cv::ellipse(body, at(0.5, 0.36), cv::Size(len(0.3, w), len(0.2, h)), 0, 0, 360, 255, cv::FILLED);
      break;
    }
    case ObjectShape::Generic:
      cv::ellipse(body, at(0.5, 0.5), cv::Size(std::max(1, w / 2), std::max(1, h / 2)), 0, 0, 360, 255, cv::FILLED);
      break;
  }
  body.setTo(0, dark);  // a pixel is one or the other
}

cv::Mat makeBackground(int width, int height, std::uint32_t seed) {
  cv::Mat image(height, width, CV_8UC3);
  const int horizon = static_cast<int>(kHorizonFraction * height);
  for (int y = 0; y < height; ++y) {
    const double t = horizon > 0 ? std::min(1.0, static_cast<double>(y) / horizon) : 1.0;
    const cv::Vec3b colour = y < horizon ? cv::Vec3b(cv::saturate_cast<uchar>(235 - 40 * t),
                                                     cv::saturate_cast<uchar>(205 - 30 * t),
                                                     cv::saturate_cast<uchar>(170 - 20 * t))
                                         : cv::Vec3b(96, 104, 110);
    image.row(y).setTo(colour);
  }
  // A textured ground: noise, blurred into blotches, plus a few lane marks.
  cv::RNG rng(seed * 747796405u + 2891336453u);
  cv::Mat noise(height, width, CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 14);
  cv::GaussianBlur(noise, noise, cv::Size(7, 7), 0);
  cv::Mat ground = image.rowRange(horizon, height);
  cv::Mat ground16;
  ground.convertTo(ground16, CV_16SC3);
  ground16 += noise.rowRange(horizon, height);
  ground16.convertTo(ground, CV_8UC3);
  for (int i = 0; i < 4; ++i) {
    const int y = horizon + (height - horizon) * (i + 1) / 5;
    for (int x = static_cast<int>(rng.uniform(0, 40)); x < width; x += 90)
      cv::line(image, {x, y}, {x + 40, y}, cv::Scalar(200, 210, 215), std::max(1, (height - horizon) / 60));
  }
  return image;
}

}  // namespace

SceneRenderer::SceneRenderer(int width, int height, const ClassNames& classes, RenderOptions options)
    : width_(width), height_(height), classes_(classes), options_(options) {
  if (width < kMinRenderSide || width > kMaxRenderSide || height < kMinRenderSide || height > kMaxRenderSide)
    throw std::invalid_argument("render size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is outside [" + std::to_string(kMinRenderSide) + ", " + std::to_string(kMaxRenderSide) +
                                "] pixels per side");
  if (!std::isfinite(options.sensor_noise) || options.sensor_noise < 0)
    throw std::invalid_argument("sensor noise must be finite and >= 0");
  background_ = makeBackground(width, height, options.seed);
}

RenderedFrame SceneRenderer::render(std::int64_t frame, const std::vector<io::TrackedBox>& rows) const {
  RenderedFrame out;
  out.image = background_.clone();
  cv::Mat owner(height_, width_, CV_32S, cv::Scalar(0));  // 1 + index of the row a pixel shows
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (const io::TrackedBox& row : rows) {
    const Box& b = row.box;
    if (!std::isfinite(b.x1) || !std::isfinite(b.y1) || !std::isfinite(b.x2) || !std::isfinite(b.y2))
      throw std::invalid_argument("frame " + std::to_string(frame) + " id " + std::to_string(row.id) +
                                  ": the box is not finite");
  }
  // Far to near: a lower bottom edge stands nearer on the ground; then the taller; then the id.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Box &p = rows[a].box, &q = rows[b].box;
    if (p.y2 != q.y2) return p.y2 < q.y2;
    if (p.height() != q.height()) return p.height() < q.height();
    return rows[a].id < rows[b].id;
  });
  std::vector<long> outline_pixels(rows.size(), 0);
  const cv::Vec3b wheel(28, 28, 32);
  for (const std::size_t i : order) {
    const io::TrackedBox& row = rows[i];
    const int x1 = std::clamp(static_cast<int>(std::floor(row.box.x1)), 0, width_);
    const int y1 = std::clamp(static_cast<int>(std::floor(row.box.y1)), 0, height_);
    const int x2 = std::clamp(static_cast<int>(std::ceil(row.box.x2)), 0, width_);
    const int y2 = std::clamp(static_cast<int>(std::ceil(row.box.y2)), 0, height_);
    if (x2 - x1 < 2 || y2 - y1 < 2) continue;
    const std::optional<ClassId> id = classes_.find(row.type);
    const ObjectShape shape = id ? shapeOf(classes_.name(*id)) : ObjectShape::Generic;
    cv::Mat body, dark;
    drawOutline(shape, x2 - x1, y2 - y1, body, dark);
    const Appearance look = appearanceOf(options_.seed, row.id);
    const int mark = static_cast<int>(i) + 1;
    for (int y = 0; y < body.rows; ++y) {
      const uchar* b = body.ptr<uchar>(y);
      const uchar* d = dark.ptr<uchar>(y);
      cv::Vec3b* pixel = out.image.ptr<cv::Vec3b>(y1 + y) + x1;
      int* who = owner.ptr<int>(y1 + y) + x1;
      for (int x = 0; x < body.cols; ++x) {
        if (!b[x] && !d[x]) continue;
        ++outline_pixels[i];
        pixel[x] = d[x] ? wheel : (firstColour(look, x, y) ? look.first : look.second);
        who[x] = mark;
      }
    }
  }
  std::vector<long> shown(rows.size(), 0);
  for (int y = 0; y < height_; ++y) {
    const int* who = owner.ptr<int>(y);
    for (int x = 0; x < width_; ++x)
      if (who[x] > 0) ++shown[static_cast<std::size_t>(who[x] - 1)];
  }
  out.visible.resize(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.visible[i] = outline_pixels[i] > 0 ? static_cast<double>(shown[i]) / static_cast<double>(outline_pixels[i]) : 0.0;

  if (options_.sensor_noise > 0) {
    cv::RNG rng(options_.seed * 2654435761u ^ static_cast<std::uint32_t>(frame * 40503u + 1u));
    cv::Mat noise(height_, width_, CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, options_.sensor_noise);
    cv::Mat image16;
    out.image.convertTo(image16, CV_16SC3);
    image16 += noise;
    image16.convertTo(out.image, CV_8UC3);
  }
  return out;
}

void applyRenderedVisibility(std::vector<io::TrackedBox>& rows, const std::vector<double>& visible) {
  if (rows.size() != visible.size())
    throw std::invalid_argument("applyRenderedVisibility: " + std::to_string(rows.size()) + " rows but " +
                                std::to_string(visible.size()) + " visible fractions");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].visibility *= visible[i];
    rows[i].occluded = visible[i] >= 0.95 ? 0 : (visible[i] >= 0.5 ? 1 : 2);
  }
}

}  // namespace cort::synth
