// cort-reid's per-class limits (limits.max_per_class) over DDS: a frame with more detections of a
// limited class than its limit gets embeddings for that class's highest-scored ones only, the
// EmbeddingFrame lists its rows (detection_index) and the rest are counted (limited); classes
// not named are not limited.
//
// DDS domain 64, on the loopback profile; cort-reid is a child stopped by its destructor.

#include <filesystem>
#include <string>
#include <vector>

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

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

TEST(ReidLimits, AClassOverItsLimitGetsItsHighestScoresEmbeddedAndTheRestCounted) {
  constexpr int kDomain = 64;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("reid-limits");
  ChildProcess reid(std::string(CORT_REID_BIN) + " -q --frames 1 --set 'limits.max_per_class={Car: 2}'" +
                        domainArg(kDomain) + statsArg(dir / "reid.json"),
                    dir / "reid.log");

  cort::dds::Participant participant("reid_limits_test", kDomain);
  cort::dds::Writer<cort::msg::Image, cort::msg::ImagePubSubType> images(
      participant, cort::dds::topic::kImages, cort::dds::imagesQos(cort::dds::Reliability::Reliable));
  cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections(
      participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  cort::dds::Reader<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType> embeddings(
      participant, cort::dds::topic::kEmbeddings, cort::dds::embeddingsQos());
  ASSERT_TRUE(images.waitForReaders(1, 30s)) << reid.log();
  ASSERT_TRUE(detections.waitForReaders(1, 30s)) << reid.log();

  cv::Mat picture(96, 128, CV_8UC3);
  cv::randu(picture, cv::Scalar::all(0), cv::Scalar::all(255));
  ASSERT_TRUE(images.write(cort::vision::toImageMessage(picture, "cam", 0, cort::vision::ImageEncoding::Bgr8)));
  cort::Frame frame;
  frame.number = 0;
  // Four cars (limit 2: the 0.9 and 0.8 ones, detections 1 and 3) and a pedestrian (no limit).
  frame.detections = {{0, 0.5f, cort::Box{0, 0, 20, 20}},  {0, 0.9f, cort::Box{20, 0, 40, 20}},
                      {0, 0.7f, cort::Box{40, 0, 60, 20}}, {0, 0.8f, cort::Box{60, 0, 80, 20}},
                      {1, 0.1f, cort::Box{80, 0, 100, 40}}};
  cort::msg::DetectionFrame message = cort::dds::toDetectionsMessage(frame, {"cam", 1, 128, 96});
  message.class_names({"Car", "Pedestrian"});
  ASSERT_TRUE(detections.write(message));

  const auto answer = embeddings.take(30s);
  ASSERT_TRUE(answer.has_value()) << reid.log();
  EXPECT_EQ(std::vector<std::int32_t>(answer->detection_index().begin(), answer->detection_index().end()),
            (std::vector<std::int32_t>{1, 3, 4}));
  ASSERT_GT(answer->dimension(), 0u);
  EXPECT_EQ(answer->values().size(), 3u * answer->dimension());
  // The tracker's side accepts it: the three rows present, the two cars without embeddings.
  const cort::Frame joined = cort::dds::toFrame(message, &*answer);
  EXPECT_EQ(joined.embedded, (std::vector<char>{0, 1, 0, 1, 1}));
  ASSERT_EQ(reid.wait(60s), 0) << reid.log();
  const auto embedded = readStats(dir / "reid.json");
  EXPECT_EQ(count(embedded, "embeddings"), 3u) << embedded.dump();
  EXPECT_EQ(count(embedded, "limited"), 2u) << embedded.dump();
}

}  // namespace
