// Bad input to the camera pipeline over DDS (issue 10's tests): each a clear error, no crash.
//
// - A source that dies mid-stream (a camera's feed stopping, here a folder whose sixth image is
//   cut short): cort-detector publishes the five good frames, then end_of_stream, so cort-tracker
//   ends the run; it exits 1 naming the file and frame. (An unreadable video, a vanished image
//   and a camera that does not exist: FrameSource's tests in motion_detector_test; a model with
//   an unexpected output shape: yolo_detector_test.)
// - Images whose size disagrees with their header, published to cort-reid: a bgr8 sample with
//   a byte short of width x height x 3, and a JPEG that decodes to another size than it says.
//   cort-reid skips each, counts it (invalid_images) and names topic, stream, frame and what is
//   wrong; the good frame after them is embedded.
//
// DDS domains 75 and 76, on the loopback profile; every process is a child stopped by its
// destructor.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/vision/image_message.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

TEST(CameraBadInput, ASourceThatDiesMidStreamEndsTheStreamAfterItsGoodFramesAndExitsOne) {
  constexpr int kDomain = 75;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("camera-dies");
  const auto synth = runCommand(std::string(CORT_SYNTH_BIN) + " --preset mix-2-2-2 --frames 10 --width 160 --height 96 "
                                "--render png --output " + (dir / "clip").string());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const fs::path broken = dir / "clip" / "img1" / "000006.png";
  std::ofstream(broken, std::ios::trunc) << "\x89PNG\r\n";  // the feed stops inside frame 5

  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --wait-subscribers 0 --idle-timeout 3" +
                           domainArg(kDomain) + statsArg(dir / "tracker.json"),
                       dir / "tracker.log");
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream cam --wait-timeout 30 " +
                                   (dir / "clip" / "img1").string() + domainArg(kDomain) + statsArg(dir / "detector.json"));
  EXPECT_EQ(detector.exit_code, 1) << detector.output;
  EXPECT_NE(detector.output.find("cort-detector: error: " + broken.string() +
                                 ": not an image OpenCV can decode; ending stream 'cam' after 5 frames"),
            std::string::npos)
      << detector.output;
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();

  const auto detected = readStats(dir / "detector.json");
  EXPECT_EQ(count(detected, "frames"), 5u);
  EXPECT_TRUE(detected.value("ended", false)) << detected.dump();
  EXPECT_NE(detected.value("source_error", std::string()).find("000006.png"), std::string::npos) << detected.dump();
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), 5u) << tracked.dump();
  EXPECT_EQ(count(tracked, "runs_ended_end_of_stream"), 1u) << tracked.dump();
  EXPECT_EQ(count(tracked, "invalid_frames"), 0u);
}

TEST(CameraBadInput, ImagesWhoseSizeDisagreesWithTheirHeaderAreCountedAndNamedByCortReid) {
  constexpr int kDomain = 76;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("reid-bad-images");
  ChildProcess reid(std::string(CORT_REID_BIN) + " -q --frames 1" + domainArg(kDomain) + statsArg(dir / "reid.json"),
                    dir / "reid.log");

  cort::dds::Participant participant("camera_bad_input_test", kDomain);
  cort::dds::Writer<cort::msg::Image, cort::msg::ImagePubSubType> images(
      participant, cort::dds::topic::kImages, cort::dds::imagesQos(cort::dds::Reliability::Reliable));
  cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections(
      participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  ASSERT_TRUE(images.waitForReaders(1, 30s)) << reid.log();
  ASSERT_TRUE(detections.waitForReaders(1, 30s)) << reid.log();

  cv::Mat picture(48, 64, CV_8UC3);
  cv::randu(picture, cv::Scalar::all(0), cv::Scalar::all(255));
  namespace vision = cort::vision;
  cort::msg::Image short_raw = vision::toImageMessage(picture, "cam", 0, vision::ImageEncoding::Bgr8);
  short_raw.data().pop_back();
  cort::msg::Image lying = vision::toImageMessage(picture, "cam", 1, vision::ImageEncoding::Jpeg);
  lying.height(50);
  const cort::msg::Image good = vision::toImageMessage(picture, "cam", 2, vision::ImageEncoding::Jpeg);
  for (const cort::msg::Image* image : std::initializer_list<const cort::msg::Image*>{&short_raw, &lying, &good}) {
    ASSERT_TRUE(images.write(*image));
    ASSERT_TRUE(images.waitForAcknowledgments(10s));
  }
  for (std::int64_t f = 0; f < 3; ++f) {
    cort::Frame frame;
    frame.number = f;
    frame.detections = {{0, 0.9f, cort::Box{10, 10, 30, 40}}};
    cort::msg::DetectionFrame message = cort::dds::toDetectionsMessage(frame, {"cam", 1, 64, 48});
    message.class_names({"Car"});
    ASSERT_TRUE(detections.write(message));
  }
  ASSERT_EQ(reid.wait(60s), 0) << reid.log();
  const std::string log = reid.log();
  EXPECT_NE(log.find("cort/images frame 0: bgr8 data of 9215 bytes, not 64x48x3 = 9216 (stream 'cam')"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("cort/images stream 'cam' frame 1: the jpeg is 64x48, its header says 64x50"), std::string::npos)
      << log;
  const auto embedded = readStats(dir / "reid.json");
  EXPECT_EQ(count(embedded, "invalid_images"), 2u) << embedded.dump();
  EXPECT_EQ(count(embedded, "frames"), 1u) << embedded.dump();
  EXPECT_EQ(count(embedded, "embeddings"), 1u) << embedded.dump();
}

}  // namespace
