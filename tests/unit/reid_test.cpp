// cort-reid's pieces: the hsv-stripes embedding re-identifies rendered objects (the same identity
// in two frames is more alike than two identities), and cort/images samples round-trip through
// raw and JPEG encodings while bad ones are refused naming the topic, stream, frame and field.

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/reid/hsv_stripe_embedder.hpp"
#include "cort/synth/scene_renderer.hpp"
#include "cort/vision/image_message.hpp"
#include "support/thrown_message.hpp"

namespace cort {
namespace {

double cosine(const std::vector<float>& a, const std::vector<float>& b) {
  double dot = 0, na = 0, nb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) dot += a[i] * b[i], na += a[i] * a[i], nb += b[i] * b[i];
  return dot / std::sqrt(na * nb);
}

io::TrackedBox object(std::int64_t id, const char* type, double x, double y, double w, double h) {
  io::TrackedBox r;
  r.id = id;
  r.type = type;
  r.box = Box{x, y, x + w, y + h};
  return r;
}

TEST(HsvStripeEmbedder, TheSameIdentityIsMoreAlikeThanAnother) {
  const ClassNames classes({"Car", "Pedestrian", "Cyclist"});
  const synth::SceneRenderer renderer(640, 360, classes, {9, 2.0});
  const reid::HsvStripeEmbedder embedder;
  EXPECT_EQ(embedder.dimension(), 6 * (8 + 1 + 4));
  // Eight pedestrians, seen in two frames at different places and sizes.
  double same = 0, other = 0;
  int others = 0;
  std::vector<std::vector<float>> first, second;
  for (std::int64_t id = 1; id <= 8; ++id) {
    const auto a = object(id, "Pedestrian", 50, 100, 40, 110);
    const auto b = object(id, "Pedestrian", 400, 120, 48, 130);
    first.push_back(embedder.embed(renderer.render(0, {a}).image, a.box));
    second.push_back(embedder.embed(renderer.render(7, {b}).image, b.box));
  }
  for (std::size_t i = 0; i < first.size(); ++i) {
    double norm = 0;
    for (const float x : first[i]) norm += x * x;
    EXPECT_NEAR(norm, 1.0, 1e-5);
    same += cosine(first[i], second[i]);
    for (std::size_t j = 0; j < second.size(); ++j)
      if (j != i) other += cosine(first[i], second[j]), ++others;
  }
  same /= static_cast<double>(first.size());
  other /= others;
  EXPECT_GT(same, 0.9);
  EXPECT_LT(other, same - 0.2) << "same " << same << " other " << other;
  // The nearest of each first view among the second views is itself.
  int right = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < second.size(); ++j)
      if (cosine(first[i], second[j]) > cosine(first[i], second[best])) best = j;
    right += best == i;
  }
  EXPECT_GE(right, 7);
}

TEST(HsvStripeEmbedder, BoxesOutsideTheImageAndBadOptions) {
  const reid::HsvStripeEmbedder embedder;
  const cv::Mat image(100, 100, CV_8UC3, cv::Scalar(0, 0, 255));
  const std::vector<float> outside = embedder.embed(image, Box{200, 200, 300, 300});
  double norm = 0;
  for (const float x : outside) norm += x * x;
  EXPECT_NEAR(norm, 1.0, 1e-5);
  EXPECT_THROW(reid::HsvStripeEmbedder({0, 8, 4, 48, 48}), std::invalid_argument);
  EXPECT_THROW(embedder.embed(cv::Mat(10, 10, CV_8UC1), Box{0, 0, 5, 5}), std::invalid_argument);
}

TEST(ImageMessage, RawAndJpegRoundTripAndBadSamplesAreRefused) {
  cv::Mat image(48, 64, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  const msg::Image raw = vision::toImageMessage(image, "cam0", 3, vision::ImageEncoding::Bgr8);
  EXPECT_EQ(raw.encoding(), "bgr8");
  EXPECT_EQ(raw.data().size(), 48u * 64u * 3u);
  EXPECT_EQ(cv::norm(vision::fromImageMessage(raw), image, cv::NORM_INF), 0.0);
  const msg::Image jpeg = vision::toImageMessage(image, "cam0", 3, vision::ImageEncoding::Jpeg);
  EXPECT_EQ(jpeg.encoding(), "jpeg");
  EXPECT_EQ(vision::fromImageMessage(jpeg).size(), image.size());

  const auto errorOf = [](const msg::Image& m) {
    return cort::testing::thrownMessage<std::invalid_argument>([&] { vision::fromImageMessage(m); });
  };
  msg::Image short_raw = raw;
  short_raw.data().pop_back();
  EXPECT_EQ(errorOf(short_raw), "cort/images frame 3: bgr8 data of 9215 bytes, not 64x48x3 = 9216 (stream 'cam0')");
  msg::Image lying = jpeg;
  lying.width(65);
  EXPECT_EQ(errorOf(lying), "cort/images stream 'cam0' frame 3: the jpeg is 64x48, its header says 65x48");
  msg::Image garbage = jpeg;
  garbage.data().assign(100, 7);
  EXPECT_EQ(errorOf(garbage), "cort/images stream 'cam0' frame 3: the jpeg data does not decode");
  msg::Image png = raw;
  png.encoding("png");
  EXPECT_EQ(errorOf(png), "cort/images frame 3: encoding 'png' is neither bgr8 nor jpeg (stream 'cam0')");
  msg::Image huge = raw;
  huge.width(100000);
  EXPECT_NE(errorOf(huge).find("is outside 1..8192 per side"), std::string::npos);
}

}  // namespace
}  // namespace cort
