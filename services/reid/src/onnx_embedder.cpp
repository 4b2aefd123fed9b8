#include "cort/reid/onnx_embedder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cort::reid {

namespace {

std::string shapeText(const cv::Mat& m) {
  std::string text = "[";
  for (int d = 0; d < m.dims; ++d) text += (d ? ", " : "") + std::to_string(m.size[d]);
  return text + "]";
}

// Whether `m` is [n, D] or [n, D, 1, 1]; D is m.size[1].
bool isEmbeddingShape(const cv::Mat& m, int n) {
  if (m.type() != CV_32F || m.size[0] != n) return false;
  if (m.dims == 2) return true;
  return m.dims == 4 && m.size[2] == 1 && m.size[3] == 1;
}

}  // namespace

OnnxEmbedder::OnnxEmbedder(OnnxEmbedderOptions options) : options_(std::move(options)) {
  if (options_.input.width < 8 || options_.input.height < 8 || options_.input.width > 4096 ||
      options_.input.height > 4096)
    throw std::invalid_argument("onnx: input size must be in [8, 4096] per side");
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(options_.mean[c])) throw std::invalid_argument("onnx: mean must be finite");
    if (!(options_.std[c] > 0) || !std::isfinite(options_.std[c])) throw std::invalid_argument("onnx: std must be > 0");
  }
  if (options_.batch < 1 || options_.batch > 1024) throw std::invalid_argument("onnx: batch must be in [1, 1024]");
  const std::string& file = options_.model;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw std::runtime_error(file + ": no such model file");
  try {
    net_ = cv::dnn::readNetFromONNX(file);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(file + ": OpenCV cannot load this ONNX model: " + e.msg);
  }
  if (net_.empty()) throw std::runtime_error(file + ": OpenCV cannot load this ONNX model");
  model_name_ = "onnx:" + std::filesystem::path(file).filename().string();

  // One blank crop: the output's shape and D, and whether the input size is the model's.
  const cv::Mat blank(options_.input, CV_8UC3, cv::Scalar::all(0));
  cv::Mat out;
  try {
    net_.setInput(toBlob({blank}, false));
    out = net_.forward();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(file + ": the model does not run on a 1x3x" + std::to_string(options_.input.height) + "x" +
                             std::to_string(options_.input.width) + " input (onnx.input_size " +
                             std::to_string(options_.input.width) + "x" + std::to_string(options_.input.height) +
                             "): " + e.msg);
  }
  if (!isEmbeddingShape(out, 1))
    throw std::runtime_error(file + ": the model's output " + shapeText(out) +
                             " is not an embedding: expected [N, D] or [N, D, 1, 1] of 32-bit floats");
  dimension_ = out.size[1];
  if (dimension_ <= 0) throw std::runtime_error(file + ": the model's output " + shapeText(out) + " has D = 0");

  // Two crops: a model exported with a fixed batch of 1 fails here (or answers one row), and is
  // then run one crop at a time.
  batch_ = 1;
  if (options_.batch > 1) {
    try {
      net_.setInput(toBlob({blank, blank}, false));
      const cv::Mat two = net_.forward();
      if (isEmbeddingShape(two, 2) && two.size[1] == dimension_) batch_ = options_.batch;
    } catch (const cv::Exception&) {
      // fixed batch: one by one
    }
  }
}

cv::Mat OnnxEmbedder::toBlob(const std::vector<cv::Mat>& crops, bool normalise) const {
  // By hand rather than by cv::dnn::blobFromImages, which takes one scale for every channel
  // (per-channel std came in OpenCV 4.8) and, in 4.6, costs about 6 ms per 128 x 256 crop here
  // against 0.3 ms for this: resize, split, then each plane scaled and shifted into the blob.
  const int w = options_.input.width, h = options_.input.height;
  const int shape[] = {static_cast<int>(crops.size()), 3, h, w};
  cv::Mat blob(4, shape, CV_32F);
  cv::Mat resized;
  std::vector<cv::Mat> bgr;
  for (std::size_t i = 0; i < crops.size(); ++i) {
    cv::resize(crops[i], resized, options_.input, 0, 0, cv::INTER_LINEAR);
    cv::split(resized, bgr);
    for (int c = 0; c < 3; ++c) {
      cv::Mat plane(h, w, CV_32F, blob.ptr<float>(static_cast<int>(i), c));
      const cv::Mat& source = bgr[static_cast<std::size_t>(options_.rgb ? 2 - c : c)];
      const double scale = normalise ? 1.0 / (255.0 * options_.std[c]) : 1.0;
      const double shift = normalise ? -options_.mean[c] / options_.std[c] : 0.0;
      source.convertTo(plane, CV_32F, scale, shift);
    }
  }
  return blob;
}

cv::Mat OnnxEmbedder::run(const std::vector<cv::Mat>& crops) {
  const int n = static_cast<int>(crops.size());
  const cv::Mat blob = toBlob(crops, true);
  cv::Mat out;
  try {
    net_.setInput(blob);
    out = net_.forward();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(options_.model + ": the model failed to run: " + e.msg);
  }
  if (!isEmbeddingShape(out, n) || out.size[1] != dimension_)
    throw std::runtime_error(options_.model + ": the model's output for " + std::to_string(n) + " crops is " +
                             shapeText(out) + ", not [" + std::to_string(n) + ", " + std::to_string(dimension_) + "]");
  const int rows_by_d[] = {n, dimension_};
  return out.reshape(1, 2, rows_by_d).clone();  // net_ reuses its output buffer
}

cv::Mat OnnxEmbedder::forward(const std::vector<cv::Mat>& crops) {
  cv::Mat rows(static_cast<int>(crops.size()), dimension_, CV_32F);
  for (std::size_t first = 0; first < crops.size(); first += static_cast<std::size_t>(batch_)) {
    const std::size_t last = std::min(crops.size(), first + static_cast<std::size_t>(batch_));
    const cv::Mat part = run(std::vector<cv::Mat>(crops.begin() + first, crops.begin() + last));
    part.copyTo(rows.rowRange(static_cast<int>(first), static_cast<int>(last)));
  }
  return rows;
}

void OnnxEmbedder::embed(const cv::Mat& image, const std::vector<Box>& boxes, cv::Mat& out) {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("onnx: an image must be 8-bit BGR");
  out.create(static_cast<int>(boxes.size()), dimension_, CV_32F);
  out.setTo(0);  // rows of empty boxes stay zero: normalizeRows makes them uniform
  std::vector<cv::Mat> crops;
  std::vector<int> rows;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const cv::Rect r = pixelRect(boxes[i], image.size());
    if (r.empty()) continue;
    crops.push_back(image(r));
    rows.push_back(static_cast<int>(i));
  }
  if (!crops.empty()) {
    const cv::Mat values = forward(crops);
    for (std::size_t k = 0; k < rows.size(); ++k) values.row(static_cast<int>(k)).copyTo(out.row(rows[k]));
  }
  normalizeRows(out);
}

}  // namespace cort::reid
