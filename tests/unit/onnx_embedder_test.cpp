// cort-reid's onnx backend on ONNX models this test generates (tests/support/make_reid_models.py,
// Debian's python3-onnx), whose embeddings are known in closed form: on a crop of one colour,
// global average pooling gives the per-channel value after mean/std normalisation, so every row
// is checked against the formula, after L2. Also: batch and one-by-one give the same rows, a
// model with a fixed batch of 1 runs one by one, and each bad model is a clear error naming the
// file. And the per-class limits (selectForEmbedding). Skips the model tests, saying so, when
// /usr/bin/python3 cannot import onnx.

#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/reid/embedding_selection.hpp"
#include "cort/reid/make_embedder.hpp"
#include "cort/reid/onnx_embedder.hpp"
#include "integration/run_command.hpp"
#include "unit/detector_test_support.hpp"

namespace cort::reid {
namespace {

namespace fs = std::filesystem;

namespace test_support = detector::test_support;
using test_support::errorOf;

const fs::path& models() {
  static const fs::path dir = test_support::generatedModels("make_reid_models.py", "reid-models");
  return dir;
}

#define REQUIRE_MODELS() \
  if (models().empty()) GTEST_SKIP() << "/usr/bin/python3 cannot import onnx (Debian python3-onnx): no test models"

OnnxEmbedderOptions optionsFor(const char* model, int batch = 16) {
  OnnxEmbedderOptions o;
  o.model = (models() / model).string();
  o.input = {16, 32};
  o.batch = batch;
  return o;
}

// Three crops of one colour each (BGR), side by side in a 90 x 40 image, and a box outside it.
const std::array<cv::Scalar, 3> kColours{cv::Scalar(10, 200, 60), cv::Scalar(250, 5, 120), cv::Scalar(0, 0, 0)};

cv::Mat image() {
  cv::Mat m(40, 90, CV_8UC3);
  for (int k = 0; k < 3; ++k) m(cv::Rect(30 * k, 0, 30, 40)).setTo(kColours[static_cast<std::size_t>(k)]);
  return m;
}

std::vector<Box> boxes() {
  return {Box{0, 0, 30, 40}, Box{30, 5, 60, 35}, Box{62, 0, 88, 40}, Box{200, 200, 220, 230}};
}

// What GlobalAveragePool gives on a crop of colour `bgr`: per channel, in the model's order,
// (value / 255 - mean) / std.
std::array<double, 3> pooled(const cv::Scalar& bgr, const OnnxEmbedderOptions& o) {
  std::array<double, 3> v{};
  for (int c = 0; c < 3; ++c) {
    const double pixel = o.rgb ? bgr[2 - c] : bgr[c];
    v[static_cast<std::size_t>(c)] = (pixel / 255.0 - o.mean[static_cast<std::size_t>(c)]) / o.std[static_cast<std::size_t>(c)];
  }
  return v;
}

std::vector<double> unit(std::vector<double> v) {
  double n = 0;
  for (double x : v) n += x * x;
  for (double& x : v) x /= std::sqrt(n);
  return v;
}

// To float precision: the network averages 512 float32 values per channel (a 16 x 32 crop), a
// few units of 1e-6 away from the double formula.
void expectRow(const cv::Mat& rows, int r, const std::vector<double>& expected) {
  ASSERT_EQ(rows.cols, static_cast<int>(expected.size()));
  for (int k = 0; k < rows.cols; ++k)
    EXPECT_NEAR(rows.at<float>(r, k), expected[static_cast<std::size_t>(k)], 1e-5) << "row " << r << ", column " << k;
}

TEST(OnnxEmbedder, GlobalAveragePoolGivesTheNormalisedChannelMeansAfterL2) {
  REQUIRE_MODELS();
  for (const bool rgb : {true, false}) {
    OnnxEmbedderOptions o = optionsFor("gap.onnx");
    o.rgb = rgb;
    o.mean = {0.5, 0.25, 0.125};
    o.std = {0.5, 0.25, 2.0};
    OnnxEmbedder e(o);
    EXPECT_EQ(e.dimension(), 3);
    EXPECT_EQ(e.model(), "onnx:gap.onnx");
    EXPECT_EQ(e.batchSize(), 16);
    cv::Mat rows;
    e.embed(image(), boxes(), rows);
    ASSERT_EQ(rows.rows, 4);
    for (int k = 0; k < 3; ++k) {
      const auto p = pooled(kColours[static_cast<std::size_t>(k)], o);
      expectRow(rows, k, unit({p[0], p[1], p[2]}));
    }
    // No pixel in the image: the uniform unit vector, as hsv-stripes gives.
    const double u = 1 / std::sqrt(3.0);
    expectRow(rows, 3, {u, u, u});
  }
}

TEST(OnnxEmbedder, AnOutputOfShapeNByDIsTakenAsItIs) {
  REQUIRE_MODELS();
  const OnnxEmbedderOptions o = optionsFor("gap_matmul.onnx");
  OnnxEmbedder e(o);
  EXPECT_EQ(e.dimension(), 4);
  cv::Mat rows;
  e.embed(image(), boxes(), rows);
  ASSERT_EQ(rows.rows, 4);
  for (int k = 0; k < 3; ++k) {
    const auto p = pooled(kColours[static_cast<std::size_t>(k)], o);  // times M (make_reid_models.py)
    expectRow(rows, k, unit({p[0], 2 * p[1], 3 * p[2], p[0] + p[1] + p[2]}));
  }
}

TEST(OnnxEmbedder, BatchesAndOneByOneGiveTheSameRows) {
  REQUIRE_MODELS();
  std::vector<Box> many;
  for (int i = 0; i < 11; ++i) many.push_back(Box{3.0 * i, 2.0 * i, 3.0 * i + 25, 2.0 * i + 17});
  cv::Mat batched, single;
  OnnxEmbedder(optionsFor("gap_matmul.onnx", 4)).embed(image(), many, batched);  // 4 + 4 + 3
  OnnxEmbedder(optionsFor("gap_matmul.onnx", 1)).embed(image(), many, single);
  ASSERT_EQ(batched.size(), single.size());
  EXPECT_EQ(cv::norm(batched, single, cv::NORM_INF), 0.0);
}

TEST(OnnxEmbedder, AModelWithAFixedBatchOfOneRunsCropByCrop) {
  REQUIRE_MODELS();
  const OnnxEmbedderOptions o = optionsFor("fixed_batch.onnx", 8);
  OnnxEmbedder e(o);
  EXPECT_EQ(e.batchSize(), 1);
  cv::Mat rows;
  e.embed(image(), boxes(), rows);
  for (int k = 0; k < 3; ++k) {
    const auto p = pooled(kColours[static_cast<std::size_t>(k)], o);
    expectRow(rows, k, unit({p[0], p[1], p[2]}));
  }
}

TEST(OnnxEmbedder, EachBadModelIsAnErrorNamingTheFile) {
  REQUIRE_MODELS();
  const auto error = [](OnnxEmbedderOptions o) { return errorOf([&] { OnnxEmbedder e(o); }); };
  const std::string bad = (models() / "bad_shape.onnx").string();
  EXPECT_EQ(error(optionsFor("bad_shape.onnx")),
            bad + ": the model's output [1, 3, 512] is not an embedding: expected [N, D] or [N, D, 1, 1] of 32-bit floats");
  EXPECT_EQ(error(optionsFor("missing.onnx")), (models() / "missing.onnx").string() + ": no such model file");
  EXPECT_NE(error(optionsFor("not_a_model.onnx")).find((models() / "not_a_model.onnx").string() +
                                                       ": OpenCV cannot load this ONNX model"),
            std::string::npos);
  // flat_4x8 takes 4 x 8 crops only.
  const std::string flat = (models() / "flat_4x8.onnx").string();
  EXPECT_NE(error(optionsFor("flat_4x8.onnx")).find(flat + ": the model does not run on a 1x3x32x16 input (onnx.input_size 16x32)"),
            std::string::npos)
      << error(optionsFor("flat_4x8.onnx"));
  OnnxEmbedderOptions right = optionsFor("flat_4x8.onnx");
  right.input = {8, 8};
  EXPECT_NE(error(right).find("1x3x8x8"), std::string::npos);
  right.input = {4, 8};
  EXPECT_EQ(error(right), "onnx: input size must be in [8, 4096] per side");  // below the option's range
}

TEST(OnnxEmbedder, BadOptionsAreErrors) {
  OnnxEmbedderOptions o;
  o.model = "x.onnx";
  o.std = {1, 0, 1};
  EXPECT_EQ(errorOf([&] { OnnxEmbedder e(o); }), "onnx: std must be > 0");
  o.std = {1, 1, 1};
  o.batch = 0;
  EXPECT_EQ(errorOf([&] { OnnxEmbedder e(o); }), "onnx: batch must be in [1, 1024]");
  EmbedderOptions unknown;
  unknown.backend = "resnet";
  EXPECT_EQ(errorOf([&] { (void)makeEmbedder(unknown); }), "re-ID backend 'resnet' is unknown (known: hsv-stripes, onnx)");
  EXPECT_EQ(makeEmbedder(EmbedderOptions{})->model(), "hsv-stripes");
}

// --- per-class limits ---

Detection det(ClassId c, float score) {
  Detection d;
  d.class_id = c;
  d.score = score;
  return d;
}

const ClassNames kClasses({"Car", "Pedestrian", "Cyclist"});

TEST(SelectForEmbedding, KeepsTheHighestScoredNOfALimitedClassInFrameOrder) {
  // Pedestrians (1) limited to 2, cars unlimited; ties go to the earlier detection.
  const std::vector<Detection> d{det(1, 0.5f), det(0, 0.1f), det(1, 0.9f), det(1, 0.7f),
                                 det(0, 0.2f), det(1, 0.7f), det(2, 0.3f)};
  std::size_t skipped = 0;
  EXPECT_EQ(selectForEmbedding(d, kClasses, {{"pedestrian", 2}}, &skipped), (std::vector<std::size_t>{1, 2, 3, 4, 6}));
  EXPECT_EQ(skipped, 2u);
  EXPECT_EQ(selectForEmbedding(d, kClasses, {{"Pedestrian", 3}, {"Cyclist", 0}}, &skipped),
            (std::vector<std::size_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(skipped, 4u);  // added to
}

TEST(SelectForEmbedding, NoLimitOrAnUnknownClassKeepsEveryDetection) {
  const std::vector<Detection> d{det(1, 0.5f), det(0, std::nanf("")), det(1, 0.9f)};
  EXPECT_EQ(selectForEmbedding(d, kClasses, {}), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(selectForEmbedding(d, kClasses, {{"Truck", 0}}), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(selectForEmbedding(d, kClasses, {{"Car", 0}, {"Pedestrian", 1}}), (std::vector<std::size_t>{2}));
  EXPECT_TRUE(selectForEmbedding({}, kClasses, {{"Car", 1}}).empty());
}

}  // namespace
}  // namespace cort::reid
