// Incompatible QoS (services/dds/include/cort/dds/incompatible_qos.hpp): a writer and a reader of
// one topic that cannot match are reported once per endpoint, naming the topic, the side and the
// policy, with a hint; later incompatible endpoints are only counted. And cort-tracker, fed by a
// BEST_EFFORT publisher, says so instead of silently tracking nothing.
//
// Domains 135 and 136, this file's alone.

#include <algorithm>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cort/dds/incompatible_qos.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/run_command.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
using cort::dds::EndpointSide;
using cort::dds::IncompatibleQos;
using cort::dds::Reliability;
using DetectionsWriter = cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
using DetectionsReader = cort::dds::Reader<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;

// Waits for a condition that discovery makes true (no fixed sleep); false after `timeout`.
bool waitUntil(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// What a participant's handler received.
struct Reports {
  void add(const IncompatibleQos& report) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(report);
  }
  std::vector<IncompatibleQos> get() {
    std::lock_guard<std::mutex> lock(mutex);
    return received;
  }
  std::mutex mutex;
  std::vector<IncompatibleQos> received;
};

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(IncompatibleQos, PolicyNamesAndMessages) {
  EXPECT_EQ(cort::dds::qosPolicyName(fdds::RELIABILITY_QOS_POLICY_ID), "RELIABILITY");
  EXPECT_EQ(cort::dds::qosPolicyName(fdds::DURABILITY_QOS_POLICY_ID), "DURABILITY");
  EXPECT_EQ(cort::dds::qosPolicyName(fdds::DEADLINE_QOS_POLICY_ID), "DEADLINE");
  EXPECT_EQ(cort::dds::qosPolicyName(fdds::LIVELINESS_QOS_POLICY_ID), "LIVELINESS");
  EXPECT_EQ(cort::dds::qosPolicyName(static_cast<fdds::QosPolicyId_t>(99)), "policy 99");

  const IncompatibleQos reader{"cort/detections", EndpointSide::Reader, {"RELIABILITY"}};
  EXPECT_EQ(reader.message().rfind("cort/detections: this reader requests RELIABILITY that a matched writer does not "
                                   "offer, so they exchange nothing; ",
                                   0),
            0u)
      << reader.message();
  EXPECT_NE(reader.message().find("--reliability best-effort"), std::string::npos);
  const IncompatibleQos writer{"cort/solver_status", EndpointSide::Writer, {"DURABILITY", "LIVELINESS"}};
  EXPECT_NE(writer.message().find("cort/solver_status: this writer offers DURABILITY, LIVELINESS that a matched "
                                  "reader does not accept"),
            std::string::npos)
      << writer.message();
  EXPECT_NE(writer.message().find("TRANSIENT_LOCAL"), std::string::npos);

  // The counter reports the first status only, and keeps Fast DDS's total.
  cort::dds::detail::IncompatibleQosCounter counter;
  fdds::IncompatibleQosStatus status;
  status.total_count = 1;
  status.last_policy_id = fdds::RELIABILITY_QOS_POLICY_ID;
  status.policies[fdds::RELIABILITY_QOS_POLICY_ID].count = 1;
  const auto first = counter.update(status, "cort/detections", EndpointSide::Reader);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->policies, std::vector<std::string>{"RELIABILITY"});
  status.total_count = 2;
  EXPECT_FALSE(counter.update(status, "cort/detections", EndpointSide::Reader).has_value());
  EXPECT_EQ(counter.count(), 2u);
}

// A BEST_EFFORT detections writer against the default RELIABLE reader: each side reports once,
// naming RELIABILITY; a second such writer only grows the reader's count.
TEST(IncompatibleQos, BestEffortWriterAgainstReliableReaderIsReportedOnceAndCounted) {
  constexpr int kDomain = 135;
  Reports reader_reports, writer_reports, second_reports;
  cort::dds::Participant reading("incompatible_reader", kDomain);
  reading.setIncompatibleQosHandler([&](const IncompatibleQos& r) { reader_reports.add(r); });
  cort::dds::Participant writing("incompatible_writer", kDomain);
  writing.setIncompatibleQosHandler([&](const IncompatibleQos& r) { writer_reports.add(r); });

  DetectionsReader reader(reading, cort::dds::topic::kDetections, cort::dds::detectionsQos(Reliability::Reliable));
  DetectionsWriter writer(writing, cort::dds::topic::kDetections, cort::dds::detectionsQos(Reliability::BestEffort));
  ASSERT_TRUE(waitUntil([&] { return !reader_reports.get().empty() && !writer_reports.get().empty(); }, 20s))
      << "no incompatible-QoS report: reader count " << reader.incompatibleQos() << ", writer count "
      << writer.incompatibleQos();
  EXPECT_EQ(reader.matchedWriters(), 0);
  EXPECT_EQ(writer.matchedReaders(), 0);

  const IncompatibleQos on_reader = reader_reports.get().front();
  EXPECT_EQ(on_reader.topic, "cort/detections");
  EXPECT_EQ(on_reader.side, EndpointSide::Reader);
  ASSERT_FALSE(on_reader.policies.empty());
  EXPECT_EQ(on_reader.policies.front(), "RELIABILITY");
  EXPECT_NE(on_reader.message().find("--reliability best-effort"), std::string::npos) << on_reader.message();
  const IncompatibleQos on_writer = writer_reports.get().front();
  EXPECT_EQ(on_writer.side, EndpointSide::Writer);
  EXPECT_EQ(on_writer.policies.front(), "RELIABILITY");
  EXPECT_EQ(writer.incompatibleQos(), 1u);

  // A second BEST_EFFORT writer: the reader counts it and reports nothing more.
  cort::dds::Participant second("incompatible_writer2", kDomain);
  second.setIncompatibleQosHandler([&](const IncompatibleQos& r) { second_reports.add(r); });
  DetectionsWriter writer2(second, cort::dds::topic::kDetections, cort::dds::detectionsQos(Reliability::BestEffort));
  ASSERT_TRUE(waitUntil([&] { return reader.incompatibleQos() >= 2; }, 20s)) << reader.incompatibleQos();
  EXPECT_EQ(reader_reports.get().size(), 1u);
  EXPECT_EQ(writer_reports.get().size(), 1u);
  // Compatible endpoints report nothing and match.
  DetectionsReader best_effort_reader(reading, "cort/test/compatible", cort::dds::detectionsQos(Reliability::BestEffort));
  DetectionsWriter best_effort_writer(writing, "cort/test/compatible", cort::dds::detectionsQos(Reliability::BestEffort));
  ASSERT_TRUE(best_effort_writer.waitForReaders(1, 20s));
  EXPECT_EQ(best_effort_reader.incompatibleQos(), 0u);
  EXPECT_EQ(best_effort_writer.incompatibleQos(), 0u);
}

// cort-tracker (RELIABLE input by default) and a BEST_EFFORT publisher: the tracker prints the
// warning on stderr once, with the hint.
TEST(IncompatibleQos, TrackerWarnsAboutABestEffortPublisher) {
  constexpr int kDomain = 136;
  const auto dir = cort::testing::scratchDir("incompatible-tracker");
  cort::testing::ChildProcess tracker(
      {CORT_TRACKER_BIN, "--domain", std::to_string(kDomain), "-c", "synthetic", "--idle-timeout", "60"},
      dir / "cort-tracker.log");
  ASSERT_TRUE(tracker.started());
  const std::string warning = "cort-tracker: warning: cort/detections: this reader requests RELIABILITY";
  {
    cort::dds::Participant participant("best_effort_publisher", kDomain);
    Reports reports;
    participant.setIncompatibleQosHandler([&](const IncompatibleQos& r) { reports.add(r); });
    DetectionsWriter detections(participant, cort::dds::topic::kDetections,
                                cort::dds::detectionsQos(Reliability::BestEffort));
    ASSERT_TRUE(waitUntil([&] { return detections.incompatibleQos() >= 1; }, 30s))
        << "the tracker's reader was never seen; its log:\n" << tracker.log();
    EXPECT_TRUE(waitUntil([&] { return tracker.log().find(warning) != std::string::npos; }, 30s)) << tracker.log();
  }
  tracker.signal(SIGTERM);
  EXPECT_EQ(tracker.wait(30s), 0) << tracker.log();
  const std::string log = tracker.log();
  EXPECT_EQ(occurrences(log, warning), 1u) << log;
  EXPECT_NE(log.find("--reliability best-effort"), std::string::npos) << log;
}

}  // namespace
