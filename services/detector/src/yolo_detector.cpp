#include "cort/detector/yolo_detector.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cort::detector {

namespace {

std::string shapeText(const cv::Mat& m) {
  std::string text = "[";
  for (int d = 0; d < m.dims; ++d) text += (d ? ", " : "") + std::to_string(m.size[d]);
  return text + "]";
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> readClassNames(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the model's class names");
  std::vector<std::string> names;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line.empty()) throw std::runtime_error(path + ":" + std::to_string(line_number) + ": an empty class name");
    names.push_back(line);
  }
  if (names.empty()) throw std::runtime_error(path + ": no class names");
  return names;
}

}  // namespace

Letterbox letterbox(const cv::Mat& image, cv::Size input, cv::Mat& out) {
  Letterbox l;
  l.scale = std::min(static_cast<double>(input.width) / image.cols, static_cast<double>(input.height) / image.rows);
  const int w = std::max(1, static_cast<int>(std::lround(image.cols * l.scale)));
  const int h = std::max(1, static_cast<int>(std::lround(image.rows * l.scale)));
  l.pad_x = (input.width - w) / 2;
  l.pad_y = (input.height - h) / 2;
  out.create(input, image.type());
  out.setTo(cv::Scalar::all(114));
  cv::Mat resized;
  cv::resize(image, resized, {w, h}, 0, 0, cv::INTER_LINEAR);
  resized.copyTo(out(cv::Rect(static_cast<int>(l.pad_x), static_cast<int>(l.pad_y), w, h)));
  return l;
}

std::vector<YoloCandidate> decodeYolo(const cv::Mat& output, int num_classes, YoloLayout layout, float score_threshold) {
  const auto wrong = [&](const std::string& why) {
    return std::invalid_argument("the model's output " + shapeText(output) + " is not a YOLO output for " +
                                 std::to_string(num_classes) + " classes: " + why);
  };
  if (output.type() != CV_32F || output.dims != 3 || output.size[0] != 1)
    throw wrong("expected 3 dimensions of 32-bit floats, batch 1 ([1, 4+nc, N] or [1, N, 5+nc])");
  const int a = output.size[1], b = output.size[2];
  if (layout == YoloLayout::Auto) {
    if (a == 4 + num_classes) layout = YoloLayout::V8;
    else if (b == 5 + num_classes) layout = YoloLayout::V5;
    else throw wrong("neither dimension is 4+nc (v8) nor the last 5+nc (v5)");
  }
  if (layout == YoloLayout::V8 && a != 4 + num_classes) throw wrong("v8 wants [1, 4+nc, N]");
  if (layout == YoloLayout::V5 && b != 5 + num_classes) throw wrong("v5 wants [1, N, 5+nc]");
  const float* data = output.ptr<float>();
  std::vector<YoloCandidate> candidates;
  const int boxes = layout == YoloLayout::V8 ? b : a;
  for (int i = 0; i < boxes; ++i) {
    // v8: column i of a (4+nc) x N matrix; v5: row i of an N x (5+nc) one.
    const auto at = [&](int k) { return layout == YoloLayout::V8 ? data[k * b + i] : data[i * b + k]; };
    const int first_score = layout == YoloLayout::V8 ? 4 : 5;
    const float objectness = layout == YoloLayout::V8 ? 1.0f : at(4);
    int best = 0;
    float best_score = -1.0f;
    for (int c = 0; c < num_classes; ++c) {
      const float s = at(first_score + c);
      if (s > best_score) best_score = s, best = c;
    }
    const float score = objectness * best_score;
    if (!(score >= score_threshold) || !std::isfinite(score)) continue;
    const double cx = at(0), cy = at(1), w = at(2), h = at(3);
    if (!std::isfinite(cx) || !std::isfinite(cy) || !(w > 0) || !(h > 0) || !std::isfinite(w) || !std::isfinite(h)) continue;
    candidates.push_back({cv::Rect2d(cx - w / 2, cy - h / 2, w, h), best, score});
  }
  return candidates;
}

YoloDetector::YoloDetector(YoloOptions options, const ClassNames& classes) : options_(std::move(options)) {
  if (options_.input.width < 8 || options_.input.height < 8 || options_.input.width > 8192 || options_.input.height > 8192)
    throw std::invalid_argument("onnx: input size must be in [8, 8192] per side");
  if (!(options_.score_threshold >= 0 && options_.score_threshold <= 1))
    throw std::invalid_argument("onnx: score threshold must be in [0, 1]");
  if (!(options_.nms_threshold > 0 && options_.nms_threshold <= 1))
    throw std::invalid_argument("onnx: NMS threshold must be in (0, 1]");
  model_classes_ = readClassNames(options_.class_names);
  to_class_.assign(model_classes_.size(), -1);
  if (options_.class_map.empty()) {
    for (std::size_t m = 0; m < model_classes_.size(); ++m)
      for (ClassId c = 0; c < static_cast<ClassId>(classes.size()); ++c)
        if (lower(classes.name(c)) == lower(model_classes_[m])) to_class_[m] = c;
  } else {
    for (const auto& [from, to] : options_.class_map) {
      const auto m = std::find(model_classes_.begin(), model_classes_.end(), from);
      if (m == model_classes_.end())
        throw std::invalid_argument("onnx: class map: '" + from + "' is not a class of " + options_.class_names);
      const auto c = classes.find(to);
      if (!c) throw std::invalid_argument("onnx: class map: '" + to + "' is not one of the configuration's classes");
      to_class_[static_cast<std::size_t>(m - model_classes_.begin())] = *c;
    }
  }
  if (std::none_of(to_class_.begin(), to_class_.end(), [](int c) { return c >= 0; }))
    throw std::invalid_argument("onnx: no model class maps to a configuration class (give a class map)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options_.model, ec))
    throw std::runtime_error(options_.model + ": no such model file");
  try {
    net_ = cv::dnn::readNetFromONNX(options_.model);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(options_.model + ": OpenCV cannot load this ONNX model: " + e.msg);
  }
  if (net_.empty()) throw std::runtime_error(options_.model + ": OpenCV cannot load this ONNX model");
}

std::vector<Detection> YoloDetector::detect(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("onnx: an image must be 8-bit BGR");
  cv::Mat boxed;
  const Letterbox l = letterbox(image, options_.input, boxed);
  // NCHW, RGB, 0..1: what YOLO exports expect.
  net_.setInput(cv::dnn::blobFromImage(boxed, 1.0 / 255.0, options_.input, cv::Scalar(), true, false));
  cv::Mat output;
  try {
    output = net_.forward();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(options_.model + ": the model failed to run: " + e.msg);
  }
  const std::vector<YoloCandidate> candidates =
      decodeYolo(output, static_cast<int>(model_classes_.size()), options_.layout, options_.score_threshold);
  // Per-class suppression (OpenCV 4.6 has no batched NMS): one NMSBoxes per model class.
  std::vector<Detection> detections;
  for (int m = 0; m < static_cast<int>(model_classes_.size()); ++m) {
    if (to_class_[static_cast<std::size_t>(m)] < 0) continue;
    std::vector<cv::Rect2d> boxes;
    std::vector<float> scores;
    for (const YoloCandidate& c : candidates)
      if (c.model_class == m) boxes.push_back(c.box), scores.push_back(c.score);
    if (boxes.empty()) continue;
    std::vector<int> keep;
    cv::dnn::NMSBoxes(boxes, scores, options_.score_threshold, options_.nms_threshold, keep);
    for (const int k : keep) {
      const cv::Rect2d& r = boxes[static_cast<std::size_t>(k)];
      const auto back = [&](double v, double pad, double limit) { return std::clamp((v - pad) / l.scale, 0.0, limit); };
      Detection d;
      d.class_id = to_class_[static_cast<std::size_t>(m)];
      d.score = scores[static_cast<std::size_t>(k)];
      d.box = Box{back(r.x, l.pad_x, image.cols), back(r.y, l.pad_y, image.rows), back(r.x + r.width, l.pad_x, image.cols),
                  back(r.y + r.height, l.pad_y, image.rows)};
      if (d.box.x2 > d.box.x1 && d.box.y2 > d.box.y1) detections.push_back(d);
    }
  }
  return detections;
}

}  // namespace cort::detector
