#pragma once
// OnnxEmbedder: cort-reid's `onnx` backend, any NCHW re-ID network (OSNet-style) in ONNX, run by
// OpenCV dnn. Each crop is resized to the input size, scaled to [0, 1], put in the model's
// channel order and normalised per channel ((x - mean) / std); crops go through the network in
// batches. The output, [N, D] or [N, D, 1, 1], is L2-normalised here because OpenCV 4.6 has no
// LpNormalization layer.
//
// The model is run once on blank crops when it is loaded: an output of another shape, D = 0 or
// an input size the model does not take is an error then, naming the file, not at the first
// detection. A model whose batch dimension is fixed at 1 is found the same way, and its crops
// are run one by one.

#include <array>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include "cort/reid/embedder.hpp"

namespace cort::reid {

struct OnnxEmbedderOptions {
  std::string model;               // the .onnx file
  cv::Size input{128, 256};        // W x H; OSNet's is 128 x 256
  // Per channel, in the model's order (R, G, B when `rgb`), on pixels scaled to [0, 1]:
  // ImageNet's, which torchreid's models are trained with.
  std::array<double, 3> mean{0.485, 0.456, 0.406};
  std::array<double, 3> std{0.229, 0.224, 0.225};
  bool rgb = true;                 // the model takes RGB (false: BGR, OpenCV's order)
  int batch = 16;                  // crops per forward pass, at most
};

class OnnxEmbedder final : public Embedder {
 public:
  // Throws std::invalid_argument for bad options and std::runtime_error, naming the file, for a
  // model that cannot be read or whose output is not [N, D] / [N, D, 1, 1] with D > 0.
  explicit OnnxEmbedder(OnnxEmbedderOptions options);

  int dimension() const override { return dimension_; }
  // "onnx:" and the file's name (without its folder), e.g. "onnx:osnet_x0_25.onnx".
  std::string model() const override { return model_name_; }
  void embed(const cv::Mat& image, const std::vector<Box>& boxes, cv::Mat& out) override;

  // Crops per forward pass: options.batch, or 1 when the model's batch dimension is fixed.
  int batchSize() const { return batch_; }

 private:
  // The network's rows for `crops` (8-bit BGR), unnormalised: crops.size() x D.
  cv::Mat forward(const std::vector<cv::Mat>& crops);
  cv::Mat run(const std::vector<cv::Mat>& crops);  // one pass; throws on a wrong shape
  // N x 3 x H x W: the crops resized, in the model's channel order, (x / 255 - mean) / std when
  // `normalise` (else the raw values, for the start-up probe).
  cv::Mat toBlob(const std::vector<cv::Mat>& crops, bool normalise) const;

  OnnxEmbedderOptions options_;
  cv::dnn::Net net_;
  std::string model_name_;
  int dimension_ = 0;
  int batch_ = 1;
};

}  // namespace cort::reid
