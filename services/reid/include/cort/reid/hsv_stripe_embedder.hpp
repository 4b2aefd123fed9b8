#pragma once
// HsvStripeEmbedder: cort-reid's embedded default, an appearance embedding that needs no
// weights. The detection's crop is cut into horizontal stripes (a person's head, torso and legs
// fall in different ones); each stripe gets a hue histogram of its coloured pixels, one bin for
// its grey ones (low saturation or value), and a value histogram, each normalised by the
// stripe's pixel count. The whole vector is L2-normalised, so the tracker's cosine compares them.

#include <vector>

#include <opencv2/core.hpp>

#include "cort/geometry/box.hpp"
#include "cort/reid/embedder.hpp"

namespace cort::reid {

struct HsvStripeOptions {
  int stripes = 6;
  int hue_bins = 8;
  int value_bins = 4;
  int min_saturation = 48;  // below it (or below min_value) a pixel is grey, not coloured
  int min_value = 48;
};

class HsvStripeEmbedder final : public Embedder {
 public:
  // Throws std::invalid_argument for a count outside [1, 64] or a threshold outside [0, 255].
  explicit HsvStripeEmbedder(HsvStripeOptions options = {});

  // stripes x (hue_bins + 1 + value_bins).
  int dimension() const override { return dimension_; }
  std::string model() const override { return "hsv-stripes"; }

  // The embedding of `box` in `image` (8-bit BGR); the box is clipped to the image. A box with no
  // pixel in the image gets the uniform unit vector.
  std::vector<float> embed(const cv::Mat& image, const Box& box) const;
  void embed(const cv::Mat& image, const std::vector<Box>& boxes, cv::Mat& out) override;

 private:
  HsvStripeOptions options_;
  int dimension_ = 0;
};

}  // namespace cort::reid
