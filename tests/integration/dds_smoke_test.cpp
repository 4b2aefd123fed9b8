// DDS smoke test: the cort_dds foundation end to end in one process. A Writer and a Reader of
// cort/detections exchange 100 frames RELIABLE with no loss and identical content after the
// cort::Frame -> message -> cort::Frame round trip; validation errors name topic and field.
//
// Domain 101 is this test's alone: tests sharing a domain (and a topic) see each other's samples
// and, started together over SHM, sometimes never match.

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>

#include "cort/dds/blocking_queue.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/geometry/box_check.hpp"
#include "cortPubSubTypes.h"
#include "support/thrown_message.hpp"

namespace {

using namespace std::chrono_literals;
using cort::dds::Reader;
using cort::dds::Writer;

constexpr int kDomain = 101;
using DetectionsWriter = Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
using DetectionsReader = Reader<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;

// Values exactly representable as float, so the double -> float -> double round trip is exact.
cort::Frame makeFrame(int number) {
  cort::Frame frame;
  frame.number = number;
  const int count = number % 7;  // includes empty frames
  for (int i = 0; i < count; ++i) {
    const double x = 10.0 * i + number * 0.5;
    frame.detections.push_back({i % 3, 0.25f + 0.125f * static_cast<float>(i), {x, 20.0, x + 30.25, 80.5}});
  }
  return frame;
}

void expectSameFrame(const cort::Frame& a, const cort::Frame& b) {
  ASSERT_EQ(a.number, b.number);
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    EXPECT_EQ(a.detections[i].class_id, b.detections[i].class_id);
    EXPECT_EQ(a.detections[i].score, b.detections[i].score);
    EXPECT_EQ(a.detections[i].box, b.detections[i].box);
  }
}

std::string errorOf(const std::function<void()>& f) {
  return cort::testing::thrownMessage<std::invalid_argument>(f, "(no error)");
}

TEST(DdsSmoke, ReliableDetectionsArriveCompleteAndIdentical) {
  cort::dds::Participant participant("dds_smoke_test", kDomain);
  ASSERT_EQ(participant.domainId(), kDomain);
  const auto qos = cort::dds::detectionsQos(cort::dds::Reliability::Reliable);
  DetectionsReader reader(participant, cort::dds::topic::kDetections, qos, 256);
  DetectionsWriter writer(participant, cort::dds::topic::kDetections, qos);
  ASSERT_TRUE(writer.waitForReaders(1, 10s)) << "writer never matched the reader";
  ASSERT_TRUE(reader.waitForWriters(1, 10s));

  constexpr int kMessages = 100;
  const cort::dds::StreamInfo info{"cam0", 1700000000000000000LL, 1242, 375};
  for (int n = 0; n < kMessages; ++n) ASSERT_TRUE(writer.write(cort::dds::toDetectionsMessage(makeFrame(n), info)));
  EXPECT_TRUE(writer.waitForAcknowledgments(10s));

  for (int n = 0; n < kMessages; ++n) {
    auto message = reader.take(5s);
    ASSERT_TRUE(message.has_value()) << "message " << n << " of " << kMessages << " never arrived";
    EXPECT_EQ(message->stream(), "cam0");
    EXPECT_EQ(message->stamp_ns(), info.stamp_ns);
    EXPECT_EQ(message->width(), 1242u);
    EXPECT_EQ(message->height(), 375u);
    expectSameFrame(makeFrame(n), cort::dds::toFrame(*message));
  }
  EXPECT_FALSE(reader.take(100ms).has_value()) << "more messages than were written";
  EXPECT_EQ(reader.dropped(), 0u);
}

// Back-pressure (topic_io.hpp): a RELIABLE KEEP_ALL reader with a 4-sample queue and a slow
// consumer, and a writer that waits for acknowledgments every half history as cort-replay
// --max-speed does: nothing is dropped, everything arrives in order. Domain 102: this test
// writes cort/detections too, and ctest runs the tests of this file in parallel.
//
// Writer and reader are in different participants with Fast DDS's intraprocess delivery off, so
// samples go through the shared-memory transport as between the CORT processes. Measured with
// Fast DDS 2.9: through intraprocess delivery a sample the full KEEP_ALL history rejected is
// never re-sent (the reader stalls), and with writer and reader in one participant rejected
// samples are lost; services/dds/README.md lists this limit.
TEST(DdsSmoke, BackPressureLosesNothingToASlowConsumer) {
  constexpr int kBackPressureDomain = 102;
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);  // this test process only
  cort::dds::Participant participant("dds_backpressure_reader", kBackPressureDomain);
  cort::dds::Participant wparticipant("dds_backpressure_writer", kBackPressureDomain);
  const auto qos = cort::dds::detectionsQos(cort::dds::Reliability::Reliable);
  DetectionsReader reader(participant, cort::dds::topic::kDetections, qos, 4);
  EXPECT_TRUE(reader.backPressure());
  DetectionsWriter writer(wparticipant, cort::dds::topic::kDetections, qos);
  ASSERT_TRUE(writer.waitForReaders(1, 10s));
  ASSERT_TRUE(reader.waitForWriters(1, 10s));
  constexpr int kMessages = 1500;  // several times the 256-sample reader history
  std::thread producer([&] {
    const cort::dds::StreamInfo info{"cam0", 0, 1242, 375};
    for (int n = 0; n < kMessages; ++n) {
      if (n > 0 && n % (cort::dds::kDetectionsDepth / 2) == 0) {
        EXPECT_TRUE(writer.waitForAcknowledgments(30s));
      }
      EXPECT_TRUE(writer.write(cort::dds::toDetectionsMessage(makeFrame(n), info)));
    }
  });
  for (int n = 0; n < kMessages; ++n) {
    auto message = reader.take(10s);
    ASSERT_TRUE(message.has_value()) << "message " << n << " never arrived";
    ASSERT_EQ(message->frame(), n);
    if (n % 4 == 0) std::this_thread::sleep_for(200us);  // slower than the writer
  }
  producer.join();
  EXPECT_EQ(reader.dropped(), 0u);
  // Without back-pressure (BEST_EFFORT) a full queue drops its oldest sample instead.
  DetectionsReader best_effort(participant, "cort/test/best_effort",
                               cort::dds::detectionsQos(cort::dds::Reliability::BestEffort), 4);
  EXPECT_FALSE(best_effort.backPressure());
}

TEST(BlockingQueue, BothWaitModesDeliverInOrderAndTimeOut) {
  for (auto mode : {cort::dds::WaitMode::Block, cort::dds::WaitMode::Spin}) {
    cort::dds::BlockingQueue<int> queue(8);
    queue.setWaitMode(mode);
    EXPECT_FALSE(queue.pop(5ms).has_value());  // empty: times out
    std::thread producer([&] {
      for (int i = 0; i < 100; ++i) {
        while (queue.size() >= 8) std::this_thread::yield();
        queue.push(i);
      }
    });
    for (int i = 0; i < 100; ++i) {
      auto v = queue.pop(5s);
      ASSERT_TRUE(v.has_value());
      EXPECT_EQ(*v, i);
    }
    producer.join();
    EXPECT_EQ(queue.dropped(), 0u);
    // Full: the oldest goes, and is counted.
    for (int i = 0; i < 9; ++i) queue.push(i);
    EXPECT_EQ(queue.dropped(), 1u);
    EXPECT_EQ(*queue.pop(1ms), 1);
    queue.close();
    for (int i = 0; i < 7; ++i) EXPECT_TRUE(queue.pop(1ms).has_value());
    EXPECT_FALSE(queue.pop(1s).has_value());  // closed and empty: returns at once
  }
}

// A zero timeout polls: what is queued comes out, in order, and an empty queue answers at once
// in either wait mode, without a context switch (cort-record polls a second topic per message).
// Zero of any duration type, and a negative one, are the same.
TEST(BlockingQueue, AZeroTimeoutPolls) {
  for (auto mode : {cort::dds::WaitMode::Block, cort::dds::WaitMode::Spin}) {
    cort::dds::BlockingQueue<int> queue(4);
    queue.setWaitMode(mode);
    EXPECT_FALSE(queue.pop(0ns).has_value());
    EXPECT_FALSE(queue.pop(std::chrono::milliseconds(0)).has_value());
    EXPECT_FALSE(queue.pop(-1s).has_value());
    queue.push(7);
    queue.push(8);
    EXPECT_EQ(queue.pop(0ns), std::optional<int>(7));
    EXPECT_EQ(queue.pop(std::chrono::seconds(0)), std::optional<int>(8));
    EXPECT_FALSE(queue.pop(0ns).has_value());
    EXPECT_EQ(queue.size(), 0u);
    // Without entering the kernel to wait: a condition variable's wait_for(0) on an empty queue
    // is one voluntary context switch per call; a poll is none.
    rusage before{}, after{};
    ::getrusage(RUSAGE_THREAD, &before);
    for (int i = 0; i < 10000; ++i) (void)queue.pop(0ns);
    ::getrusage(RUSAGE_THREAD, &after);
    EXPECT_LT(after.ru_nvcsw - before.ru_nvcsw, 100);
  }
}

TEST(DdsSmoke, EmbeddingsRoundTrip) {
  cort::Frame frame = makeFrame(5);
  frame.embeddings.resize(5, 3);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 3; ++c) frame.embeddings(r, c) = static_cast<float>(r * 3 + c) * 0.5f;
  const auto detections = cort::dds::toDetectionsMessage(frame, {"cam0", 0, 0, 0});
  const auto embeddings = cort::dds::toEmbeddingsMessage(frame, "cam0", "test-model");
  EXPECT_EQ(embeddings.dimension(), 3u);
  const cort::Frame back = cort::dds::toFrame(detections, &embeddings);
  expectSameFrame(frame, back);
  EXPECT_EQ(back.embeddings, frame.embeddings);
}

// Lazy re-ID: an answer lists its rows; toFrame marks them present and the others absent.
TEST(DdsSmoke, LazyEmbeddingsCarryTheirDetectionIndices) {
  cort::Frame frame = makeFrame(12);
  ASSERT_EQ(frame.detections.size(), 5u);
  frame.embeddings.resize(5, 3);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 3; ++c) frame.embeddings(r, c) = static_cast<float>(r * 3 + c) * 0.5f;
  const auto detections = cort::dds::toDetectionsMessage(frame, {"cam0", 0, 0, 0});
  const auto answer = cort::dds::toEmbeddingsMessage(frame, "cam0", "test-model", {1, 4});
  EXPECT_EQ(answer.detection_index(), (std::vector<std::int32_t>{1, 4}));
  EXPECT_EQ(answer.values().size(), 6u);
  const cort::Frame back = cort::dds::toFrame(detections, &answer);
  EXPECT_EQ(back.embedded, (std::vector<char>{0, 1, 0, 0, 1}));
  EXPECT_EQ(back.embeddings.row(1), frame.embeddings.row(1));
  EXPECT_EQ(back.embeddings.row(4), frame.embeddings.row(4));
  EXPECT_TRUE(back.hasEmbedding(4));
  EXPECT_FALSE(back.hasEmbedding(0));

  auto bad = answer;
  bad.detection_index({4, 1});
  EXPECT_EQ(errorOf([&] { cort::dds::validate(bad); }),
            "cort/embeddings frame 12: detection_index[1] (1) is not above the one before (4): indices must be ascending and unique");
  bad.detection_index({1, 5});
  EXPECT_EQ(errorOf([&] { cort::dds::validate(bad, detections); }),
            "cort/embeddings frame 12: detection_index[1] is 5, not below the 5 detections");
  bad.detection_index({1, 2, 3});
  EXPECT_EQ(errorOf([&] { cort::dds::validate(bad); }),
            "cort/embeddings frame 12: values has 2 rows for 3 detection_index entries");

  const auto request = cort::dds::toEmbeddingRequest("cam0", 12, {0, 3});
  EXPECT_NO_THROW(cort::dds::validate(request, 5));
  EXPECT_EQ(errorOf([&] { cort::dds::validate(request, 3); }),
            "cort/embedding_requests frame 12: detection_index[1] is 3, not below the 3 detections");
  auto negative = request;
  negative.detection_index({-1});
  EXPECT_EQ(errorOf([&] { cort::dds::validate(negative); }),
            "cort/embedding_requests frame 12: detection_index[0] is negative (-1)");
  auto unnamed = request;
  unnamed.stream("");
  EXPECT_THROW(cort::dds::validate(unnamed), std::invalid_argument);
}

TEST(DdsSmoke, ValidationErrorsNameTopicAndField) {
  auto detections = cort::dds::toDetectionsMessage(makeFrame(12), {"cam0", 0, 0, 0});
  ASSERT_EQ(detections.detections().size(), 5u);
  detections.detections()[3].box().x2(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(errorOf([&] { cort::dds::validate(detections); }), "cort/detections frame 12: detections[3].box.x2 is NaN");

  detections = cort::dds::toDetectionsMessage(makeFrame(12), {"cam0", 0, 0, 0});
  detections.detections()[1].score(std::numeric_limits<float>::infinity());
  EXPECT_EQ(errorOf([&] { cort::dds::toFrame(detections); }),
            "cort/detections frame 12: detections[1].score is infinite");

  detections = cort::dds::toDetectionsMessage(makeFrame(12), {"cam0", 0, 0, 0});
  detections.detections().resize(cort::dds::kMaxDetections + 1);
  EXPECT_NE(errorOf([&] { cort::dds::validate(detections); }).find("cort/detections frame 12: detections has 100001"),
            std::string::npos);

  detections = cort::dds::toDetectionsMessage(makeFrame(12), {"cam0", 0, 0, 0});
  cort::msg::EmbeddingFrame embeddings;
  embeddings.stream("cam0");
  embeddings.frame(12);
  embeddings.dimension(4);
  embeddings.values().assign(19, 0.0f);
  EXPECT_EQ(errorOf([&] { cort::dds::toFrame(detections, &embeddings); }),
            "cort/embeddings frame 12: values has 19 elements, expected 5 detections x 4 = 20");

  // Unknown class ids pass: only the Tracker knows the configured classes.
  detections.detections()[0].class_id(999);
  EXPECT_NO_THROW(cort::dds::validate(detections));
}

// The magnitude bound is the core's (cort/geometry/box_check.hpp), named with the topic, frame and
// field: a finite 1e200 box is refused here as Tracker::step would refuse it.
TEST(DdsSmoke, BoxesBeyondTheCoresBoundAreRefusedNamingTheField) {
  auto detections = cort::dds::toDetectionsMessage(makeFrame(12), {"cam0", 0, 0, 0});
  detections.detections()[2].box().x1(-1e200);
  EXPECT_EQ(errorOf([&] { cort::dds::validate(detections); }),
            "cort/detections frame 12: detections[2].box.x1 is -1e+200, outside [-1e+09, 1e+09]");
  detections.detections()[2].box().x1(-cort::kMaxBoxCoordinate);  // the bound itself is a coordinate
  EXPECT_NO_THROW(cort::dds::validate(detections));

  const cort::Frame frame = makeFrame(12);
  auto group = cort::dds::toGroupFrameMessage(frame, {0, 1}, "cam0", "Car");
  group.frames()[0].detections()[1].box().y2(1e200);
  EXPECT_EQ(errorOf([&] { cort::dds::validate(group); }),
            "cort/group/Car/frames frame 12: detections[1].box.y2 is 1e+200, outside [-1e+09, 1e+09]");

  // Tracks are the tracker's predictions: finite is all they must be.
  cort::FrameResult result;
  result.frame = 7;
  cort::TrackReport far;
  far.box = {0.0, 0.0, 3e9, 10.0};
  result.tracks.push_back(far);
  auto tracks = cort::dds::toTracksMessage(result, "cam0", 0, false, cort::OutputParams{});
  EXPECT_NO_THROW(cort::dds::validate(tracks));
  tracks.tracks()[0].box().x2(std::numeric_limits<double>::infinity());
  EXPECT_EQ(errorOf([&] { cort::dds::validate(tracks); }), "cort/tracks frame 7: tracks[0].box.x2 is infinite");
}

// Class groups' batches are validated as a whole (cort-solver refuses a bad one entirely, a
// tracker refuses every answer of one): at most kMaxBatchFrames frames, ascending, an end of
// stream without frames, every frame's fields; errors name the topic, the frame and the field.
TEST(DdsSmoke, GroupBatchesAreValidatedAsAWhole) {
  const cort::Frame frame = makeFrame(12);
  auto batch = cort::dds::toGroupFrameMessage(frame, {0, 1}, "cam0", "Car");
  for (std::int64_t f = 13; f < 12 + static_cast<std::int64_t>(cort::dds::kMaxBatchFrames); ++f) {
    batch.frames().push_back(batch.frames().back());
    batch.frames().back().frame(f);
  }
  EXPECT_NO_THROW(cort::dds::validate(batch));
  batch.frames().push_back(batch.frames().back());
  batch.frames().back().frame(12 + static_cast<std::int64_t>(cort::dds::kMaxBatchFrames));
  EXPECT_EQ(errorOf([&] { cort::dds::validate(batch); }),
            "cort/group/Car/frames frame 12: frames has 65 elements, more than the limit of 64");
  batch.frames().resize(3);
  batch.frames()[2].frame(13);
  EXPECT_EQ(errorOf([&] { cort::dds::validate(batch); }),
            "cort/group/Car/frames frame 12: frames[2].frame 13 does not follow 13");
  batch.frames()[2].frame(14);
  batch.frames()[2].detection_index()[1] = -3;
  EXPECT_EQ(errorOf([&] { cort::dds::validate(batch); }),
            "cort/group/Car/frames frame 14: detection_index[1] -3 is negative or not ascending");
  batch.frames().resize(2);
  batch.end_of_stream(true);
  EXPECT_EQ(errorOf([&] { cort::dds::validate(batch); }),
            "cort/group/Car/frames frame 12: end_of_stream with 2 frames (an end of stream holds none)");
  batch.frames().clear();
  EXPECT_NO_THROW(cort::dds::validate(batch));

  cort::TrackReport report;
  report.id = 1;
  report.box = {1.0, 2.0, 3.0, 4.0};
  auto answers = cort::dds::toGroupTracksMessage({report}, cort::StageTimings{}, "cam0", "Car", 5);
  answers.frames().push_back(answers.frames().back());
  answers.frames().back().frame(6);
  EXPECT_NO_THROW(cort::dds::validate(answers));
  answers.frames().back().frame(4);
  EXPECT_EQ(errorOf([&] { cort::dds::validateBatch(answers); }),
            "cort/group/Car/tracks frame 5: frames[1].frame 4 does not follow 5");
  answers.frames().back().frame(6);
  answers.frames().back().tracks()[0].detection_index(-2);
  EXPECT_NO_THROW(cort::dds::validateBatch(answers)) << "each answer is checked at its step";
  EXPECT_EQ(errorOf([&] { cort::dds::validate(answers.frames().back(), "Car"); }),
            "cort/group/Car/tracks frame 6: tracks[0].detection_index -2 is below -1");
  answers.frames().resize(cort::dds::kMaxBatchFrames + 1);
  for (std::size_t i = 0; i < answers.frames().size(); ++i) answers.frames()[i].frame(static_cast<std::int64_t>(i));
  EXPECT_EQ(errorOf([&] { cort::dds::validateBatch(answers); }),
            "cort/group/Car/tracks frame 0: frames has 65 elements, more than the limit of 64");
}

TEST(DdsSmoke, TracksRoundTrip) {
  cort::FrameResult result;
  result.frame = 7;
  result.match_wall_us = 12.5;
  result.total_us = 20.0;
  result.timings.stage1_us = 3.0;
  cort::TrackReport report;
  report.id = 42;
  report.class_id = 2;
  report.box = {1.0, 2.0, 3.0, 4.0};
  report.vx = 0.5;
  report.state = cort::TrackState::Effective;
  report.hits = 3;
  report.detection_index = 1;
  report.stage = cort::MatchStage::Appearance;
  report.score = 0.75f;
  result.tracks.push_back(report);
  const auto message = cort::dds::toTracksMessage(result, "cam0", 99, false, cort::OutputParams{});
  const cort::FrameResult back = cort::dds::toFrameResult(message);
  ASSERT_EQ(back.tracks.size(), 1u);
  EXPECT_EQ(back.frame, 7);
  EXPECT_EQ(back.total_us, 20.0);
  EXPECT_EQ(back.timings.stage1_us, 3.0);
  const cort::TrackReport& r = back.tracks[0];
  EXPECT_EQ(r.id, 42u);
  EXPECT_EQ(r.box, report.box);
  EXPECT_EQ(r.state, cort::TrackState::Effective);
  EXPECT_EQ(r.stage, cort::MatchStage::Appearance);
  EXPECT_EQ(r.detection_index, 1);
  EXPECT_EQ(r.vx, 0.5);

  auto bad = message;
  bad.tracks()[0].state(static_cast<cort::msg::TrackState>(9));
  EXPECT_EQ(errorOf([&] { cort::dds::validate(bad); }), "cort/tracks frame 7: tracks[0].state 9 is not a TrackState");
}

}  // namespace
