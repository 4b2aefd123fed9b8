// cort-detector's onnx backend on ONNX models this test generates (tests/support/
// make_yolo_models.py, Debian's python3-onnx): constant YOLOv8 and YOLOv5 outputs, so decoding,
// letterboxing and per-class NMS are checked exactly; and the hog and cascade backends' errors.
// Skips, saying so, when /usr/bin/python3 cannot import onnx.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "cort/detector/opencv_object_detector.hpp"
#include "cort/detector/yolo_detector.hpp"
#include "integration/run_command.hpp"
#include "unit/detector_test_support.hpp"

namespace cort::detector {
namespace {

namespace fs = std::filesystem;

using test_support::classes;
using test_support::errorOf;

// The generated models' folder, or empty when python3-onnx is missing.
const fs::path& models() {
  static const fs::path dir = test_support::generatedModels("make_yolo_models.py", "yolo-models");
  return dir;
}

#define REQUIRE_MODELS() \
  if (models().empty()) GTEST_SKIP() << "/usr/bin/python3 cannot import onnx (Debian python3-onnx): no test models"

YoloOptions optionsFor(const char* model) {
  YoloOptions o;
  o.model = (models() / model).string();
  o.class_names = (models() / "classes.txt").string();
  o.class_map = {{"person", "Pedestrian"}, {"car", "Car"}};
  o.input = {32, 32};
  return o;
}

// 64 x 32 into 32 x 32: scale 0.5, padded 8 rows above and below.
const cv::Mat kImage(32, 64, CV_8UC3, cv::Scalar(10, 20, 30));

TEST(Letterbox, KeepsTheAspectAndCentres) {
  cv::Mat out;
  const Letterbox l = letterbox(kImage, {32, 32}, out);
  EXPECT_DOUBLE_EQ(l.scale, 0.5);
  EXPECT_DOUBLE_EQ(l.pad_x, 0.0);
  EXPECT_DOUBLE_EQ(l.pad_y, 8.0);
  ASSERT_EQ(out.size(), cv::Size(32, 32));
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0), cv::Vec3b(114, 114, 114));
  EXPECT_EQ(out.at<cv::Vec3b>(16, 16), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(out.at<cv::Vec3b>(31, 31), cv::Vec3b(114, 114, 114));
}

TEST(YoloDetector, V8OutputDecodesLetterboxesBackAndSuppressesPerClass) {
  REQUIRE_MODELS();
  YoloDetector detector(optionsFor("yolov8_const.onnx"), classes());
  const std::vector<Detection> d = detector.detect(kImage);
  ASSERT_EQ(d.size(), 2u);
  // The person box (cx 16, cy 16, 8 x 4 in the input) is (24, 12)-(40, 20) in the image; its
  // overlapping twin is suppressed; the car on the same box stays; the low one is dropped.
  const Detection& person = d[0].class_id == *classes().find("Pedestrian") ? d[0] : d[1];
  const Detection& car = &person == &d[0] ? d[1] : d[0];
  EXPECT_EQ(person.class_id, *classes().find("Pedestrian"));
  EXPECT_EQ(car.class_id, *classes().find("Car"));
  EXPECT_FLOAT_EQ(person.score, 0.9f);
  EXPECT_FLOAT_EQ(car.score, 0.7f);
  for (const Detection* x : {&person, &car}) {
    EXPECT_NEAR(x->box.x1, 24.0, 1e-4);
    EXPECT_NEAR(x->box.y1, 12.0, 1e-4);
    EXPECT_NEAR(x->box.x2, 40.0, 1e-4);
    EXPECT_NEAR(x->box.y2, 20.0, 1e-4);
  }
}

TEST(YoloDetector, V5OutputMultipliesObjectnessAndClassScore) {
  REQUIRE_MODELS();
  YoloDetector detector(optionsFor("yolov5_const.onnx"), classes());
  const std::vector<Detection> d = detector.detect(kImage);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].class_id, *classes().find("Car"));
  EXPECT_NEAR(d[0].score, 0.45f, 1e-6);
  EXPECT_NEAR(d[0].box.x1, 24.0, 1e-4);
  EXPECT_NEAR(d[0].box.y2, 20.0, 1e-4);
}

TEST(YoloDetector, AnUnexpectedOutputShapeAndBadFilesAreErrors) {
  REQUIRE_MODELS();
  YoloDetector bad(optionsFor("bad_shape.onnx"), classes());
  EXPECT_NE(errorOf([&] { bad.detect(kImage); }).find("the model's output [1, 7] is not a YOLO output for 3 classes"),
            std::string::npos)
      << errorOf([&] { bad.detect(kImage); });
  YoloOptions v8 = optionsFor("yolov8_const.onnx");
  v8.layout = YoloLayout::V5;
  YoloDetector wrong_layout(v8, classes());
  EXPECT_NE(errorOf([&] { wrong_layout.detect(kImage); }).find("v5 wants [1, N, 5+nc]"), std::string::npos);

  YoloOptions missing = optionsFor("nonexistent.onnx");
  EXPECT_EQ(errorOf([&] { YoloDetector(missing, classes()); }), missing.model + ": no such model file");
  YoloOptions junk = optionsFor("classes.txt");  // not a model
  EXPECT_NE(errorOf([&] { YoloDetector(junk, classes()); }).find(": OpenCV cannot load this ONNX model"), std::string::npos);
  YoloOptions unknown = optionsFor("yolov8_const.onnx");
  unknown.class_map = {{"truck", "Car"}};
  EXPECT_EQ(errorOf([&] { YoloDetector(unknown, classes()); }),
            "onnx: class map: 'truck' is not a class of " + unknown.class_names);
  unknown.class_map = {{"car", "Bus"}};
  EXPECT_EQ(errorOf([&] { YoloDetector(unknown, classes()); }),
            "onnx: class map: 'Bus' is not one of the configuration's classes");
  unknown.class_map.clear();  // by name, case-insensitive: "car" is Car
  EXPECT_NO_THROW(YoloDetector(unknown, classes()));
}

TEST(YoloDetector, DecodingIsExactOnAHandMadeOutput) {
  // [1, 4 + 2, 2], a row per attribute: cx 10 20, cy 30 40, w 4 6, h 8 10, then the two
  // classes' scores: box 0 is class 1 at 0.6, box 1 scores 0.3 at best, below 0.5.
  const int shape[] = {1, 6, 2};
  cv::Mat out(3, shape, CV_32F);
  const float v[] = {10, 20, 30, 40, 4, 6, 8, 10, 0.1f, 0.2f, 0.6f, 0.3f};
  std::copy(std::begin(v), std::end(v), out.ptr<float>());
  const auto c = decodeYolo(out, 2, YoloLayout::Auto, 0.5f);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].model_class, 1);
  EXPECT_FLOAT_EQ(c[0].score, 0.6f);
  EXPECT_DOUBLE_EQ(c[0].box.x, 8.0);   // cx 10 - w 4 / 2
  EXPECT_DOUBLE_EQ(c[0].box.y, 26.0);  // cy 30 - h 8 / 2
  EXPECT_DOUBLE_EQ(c[0].box.width, 4.0);
  EXPECT_DOUBLE_EQ(c[0].box.height, 8.0);
}

TEST(CortDetectorOnnx, PublishesTheModelsDetectionsForEveryImage) {
  REQUIRE_MODELS();
  const fs::path dir = testing::scratchDir("cort-detector-onnx");
  fs::create_directories(dir / "frames");
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(cv::imwrite((dir / "frames" / ("f" + std::to_string(i) + ".png")).string(), kImage));
  const std::string base = std::string(CORT_DETECTOR_BIN) + " " + (dir / "frames").string() +
                           " -q -c synthetic --wait-subscribers 0 --domain 227 --backend onnx --model-classes " +
                           (models() / "classes.txt").string() + " --input-size 32x32 --class-map person=Pedestrian,car=Car";
  const auto run = testing::runCommand(base + " --model " + (models() / "yolov8_const.onnx").string() + " --stats " +
                                       (dir / "stats.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(dir / "stats.json");
  const std::string stats((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(stats.find("\"detections\": 6"), std::string::npos) << stats;
  EXPECT_NE(stats.find("\"frames\": 3"), std::string::npos) << stats;
  const auto missing = testing::runCommand(base);
  EXPECT_EQ(missing.exit_code, 1) << missing.output;  // a configuration error, whether from a file or shortcuts
  EXPECT_NE(missing.output.find("backend onnx needs onnx.model and onnx.class_names (--model, --model-classes)"),
            std::string::npos)
      << missing.output;
  const auto bad = testing::runCommand(base + " --model " + (models() / "bad_shape.onnx").string());
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("is not a YOLO output for 3 classes"), std::string::npos) << bad.output;
}

TEST(OpenCvObjectDetector, HogRunsAndCascadeFilesAreChecked) {
  OpenCvObjectOptions hog;
  hog.kind = OpenCvObjectOptions::Kind::Hog;
  OpenCvObjectDetector people(hog, classes());
  EXPECT_TRUE(people.detect(cv::Mat(128, 64, CV_8UC3, cv::Scalar(90, 90, 90))).empty());  // a flat grey frame
  hog.class_name = "Bus";
  EXPECT_EQ(errorOf([&] { OpenCvObjectDetector(hog, classes()); }), "class 'Bus' is not one of the configuration's classes");
  OpenCvObjectOptions cascade;
  cascade.kind = OpenCvObjectOptions::Kind::Cascade;
  cascade.cascade = "/nonexistent/cascade.xml";
  EXPECT_EQ(errorOf([&] { OpenCvObjectDetector(cascade, classes()); }), "/nonexistent/cascade.xml: not a cascade file OpenCV can load");
  const std::string fullbody = "/usr/share/opencv4/haarcascades/haarcascade_fullbody.xml";
  if (fs::exists(fullbody)) {
    cascade.cascade = fullbody;
    OpenCvObjectDetector bodies(cascade, classes());
    EXPECT_TRUE(bodies.detect(cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90))).empty());
  }
}

}  // namespace
}  // namespace cort::detector
