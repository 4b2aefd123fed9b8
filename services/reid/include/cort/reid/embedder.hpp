#pragma once
// Embedder: what cort-reid asks of an appearance model. Given one image and boxes in it, it
// gives one L2-normalised row per box, so that the tracker's cosine compares them. The
// backends are HsvStripeEmbedder (the embedded default, no weights) and OnnxEmbedder (a re-ID
// network through OpenCV dnn); make_embedder.hpp builds the one a configuration names.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cort/geometry/box.hpp"

namespace cort::reid {

class Embedder {
 public:
  virtual ~Embedder() = default;

  virtual int dimension() const = 0;
  // The name published in EmbeddingFrame.model: a tracker compares only rows of one model.
  virtual std::string model() const = 0;

  // `out` becomes boxes.size() x dimension() CV_32F, row i the unit-length embedding of boxes[i]
  // in `image` (8-bit BGR). Boxes are clipped to the image; one with no pixel in it gets the
  // uniform unit vector. Not const: a network keeps its buffers between calls.
  virtual void embed(const cv::Mat& image, const std::vector<Box>& boxes, cv::Mat& out) = 0;
};

// The integer pixel rectangle of `box` in an image of `size` (clipped; empty when no pixel is in).
cv::Rect pixelRect(const Box& box, cv::Size size);

// Scales every row of a CV_32F matrix to unit length; an all-zero row gets the uniform unit
// vector, as a box with no pixels does (the tracker's cosine needs a unit row).
void normalizeRows(cv::Mat& rows);

}  // namespace cort::reid
