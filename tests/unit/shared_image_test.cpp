// cort::msg::SharedImage (idl/cort_shared_image.idl) to and from cv::Mat: the conversions
// cort-ping's data-sharing hop uses (services/vision/include/cort/vision/shared_image.hpp).

#include <memory>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "cort/vision/shared_image.hpp"

namespace {

using cort::msg::SharedImage;

// 2.76 MB: never on the stack.
std::unique_ptr<SharedImage> blank() { return std::make_unique<SharedImage>(); }

cv::Mat pattern(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(256));
  return image;
}

TEST(SharedImage, TheTypeIsBoundedAndPlainSoDataSharingApplies) {
  cort::msg::SharedImagePubSubType type;
  EXPECT_TRUE(type.is_bounded());
  EXPECT_TRUE(type.is_plain());
  EXPECT_EQ(cort::msg::kSharedImageMaxBytes, 1280u * 720u * 3u);
}

TEST(SharedImage, PixelsAndSizesRoundTrip) {
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{1242, 375}, std::pair{17, 3}}) {
    const cv::Mat image = pattern(w, h);
    auto message = blank();
    cort::vision::toSharedImage(image, 42, 7, *message);
    EXPECT_EQ(message->frame(), 42);
    EXPECT_EQ(message->stamp_ns(), 7);
    EXPECT_EQ(message->width(), static_cast<std::uint32_t>(w));
    EXPECT_EQ(message->height(), static_cast<std::uint32_t>(h));
    EXPECT_EQ(message->size(), static_cast<std::uint32_t>(w * h * 3));
    const cv::Mat back = cort::vision::fromSharedImage(*message);
    ASSERT_EQ(back.size(), image.size());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << w << "x" << h;
  }
  // A view into a larger image (rows not contiguous) is copied row by row.
  const cv::Mat big = pattern(64, 32);
  const cv::Mat view = big(cv::Rect(3, 2, 20, 10));
  ASSERT_FALSE(view.isContinuous());
  auto message = blank();
  cort::vision::toSharedImage(view, 1, 0, *message);
  EXPECT_EQ(cv::norm(cort::vision::fromSharedImage(*message), view, cv::NORM_INF), 0.0);
}

TEST(SharedImage, WhatDoesNotFitIsAnError) {
  auto message = blank();
  EXPECT_THROW(cort::vision::toSharedImage(pattern(1920, 1080), 0, 0, *message), std::invalid_argument);
  EXPECT_THROW(cort::vision::toSharedImage(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), 0, 0, *message),
               std::invalid_argument);
  EXPECT_THROW(cort::vision::toSharedImage(cv::Mat(), 0, 0, *message), std::invalid_argument);

  cort::vision::toSharedImage(pattern(32, 16), 9, 0, *message);
  message->size(message->size() + 1);  // the header disagrees with width x height x 3
  try {
    cort::vision::fromSharedImage(*message);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 9"), std::string::npos) << e.what();
  }
  message->width(4000);  // larger than the type holds
  message->height(4000);
  message->size(4000u * 4000u * 3u);
  EXPECT_THROW(cort::vision::fromSharedImage(*message), std::invalid_argument);
}

}  // namespace
