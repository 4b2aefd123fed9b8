// Every long-running node stops when stop() is called from another thread, whatever it is doing:
// cort-tracker's TrackerNode waiting for input, RecordNode recording, SolverNode serving with its
// own configuration and adopting (waiting for a tracker's), ReplayNode waiting for subscribers.
// Each node runs in-process on a thread; the test waits until the node is observably inside
// run() (its endpoints matched by this process, or its first log line), then calls stop() and
// expects run() to return (30 s is a hang guard, not a timing claim: run() polls every 100 ms).
//
// DDS domains 189 and 201-204: one per test, as ctest runs the cases in parallel (an adopting
// solver would adopt another case's tracker configuration).

#include <chrono>
#include <filesystem>
#include <future>
#include <mutex>
#include <streambuf>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cortPubSubTypes.h"
#include "integration/dds_pipeline.hpp"
#include "record_node.hpp"
#include "replay_node.hpp"
#include "solver_node.hpp"
#include "tracker_node.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

// Runs node.run() on a thread, calls `inside` (which returns once run() is under way), then
// stop(), and expects run() to return.
template <class Node, class Inside>
void expectStops(Node& node, Inside inside) {
  auto done = std::async(std::launch::async, [&] { node.run(); });
  inside();
  node.stop();
  ASSERT_EQ(done.wait_for(30s), std::future_status::ready) << "run() did not return after stop()";
  done.get();  // rethrows what run() threw
}

// A log the node writes on its thread while the test reads it on its own: every write takes the
// lock (no put area, so each one reaches xsputn or overflow).
class SharedLog : public std::streambuf {
 public:
  std::ostream& stream() { return stream_; }
  std::string text() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return text_;
  }
  // True once the log holds `line` (polled, at most 30 s).
  bool waitFor(const std::string& line) const {
    for (int i = 0; i < 3000; ++i) {
      if (text().find(line) != std::string::npos) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    std::lock_guard<std::mutex> lock(mutex_);
    text_.push_back(traits_type::to_char_type(c));
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::lock_guard<std::mutex> lock(mutex_);
    text_.append(s, static_cast<std::size_t>(n));
    return n;
  }

 private:
  mutable std::mutex mutex_;
  std::string text_;
  std::ostream stream_{this};
};

TEST(NodeStop, TrackerNodeWaitingForInput) {
  constexpr int kDomain = 189;
  const cort::testing::ShmCleanup cleanup(kDomain);
  SharedLog log;
  cort::service::TrackerNodeOptions options;
  const auto config = cort::testing::syntheticTrackerConfig();
  options.config = config.tracker;
  options.mode = config.mode;
  options.domain = kDomain;
  options.log = &log.stream();
  cort::service::TrackerNode node(options);
  cort::dds::Participant participant("node_stop_test", kDomain);
  cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType> detections(
      participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  // The input reader is created in run(): matched means run() is under way.
  expectStops(node, [&] { ASSERT_TRUE(detections.waitForReaders(1, 30s)) << log.text(); });
  EXPECT_EQ(node.summary().frames, 0u);
}

TEST(NodeStop, RecordNodeRecording) {
  constexpr int kDomain = 201;
  const cort::testing::ShmCleanup cleanup(kDomain);
  const fs::path dir = cort::testing::scratchDir("node-stop-record");
  SharedLog log;
  cort::tools::RecordNodeOptions options;
  options.output = (dir / "out").string();
  options.domain = kDomain;
  options.log = &log.stream();
  cort::tools::RecordNode node(options);
  expectStops(node, [&] { ASSERT_TRUE(log.waitFor("recording cort/tracks")) << log.text(); });
  EXPECT_EQ(node.summary().messages, 0u);
}

TEST(NodeStop, SolverNodeServingItsOwnConfiguration) {
  constexpr int kDomain = 202;
  const cort::testing::ShmCleanup cleanup(kDomain);
  SharedLog log;
  cort::service::SolverNodeOptions options;
  const auto config = cort::testing::syntheticTrackerConfig();
  options.config = cort::dds::pipelineConfig(config.tracker, config.mode);
  options.group = "Car";  // synthetic: per-class groups
  options.domain = kDomain;
  options.log = &log.stream();
  cort::service::SolverNode node(options);
  expectStops(node, [&] { ASSERT_TRUE(log.waitFor("solver_id")) << log.text(); });
  EXPECT_EQ(node.summary().solved, 0u);
}

TEST(NodeStop, SolverNodeAdoptingAConfiguration) {
  constexpr int kDomain = 203;
  const cort::testing::ShmCleanup cleanup(kDomain);
  SharedLog log;
  cort::service::SolverNodeOptions options;
  options.group = "Car";  // synthetic: per-class groups
  options.domain = kDomain;
  options.wait_config = 0ms;  // no time limit: only stop() ends the wait
  options.log = &log.stream();
  cort::service::SolverNode node(options);
  expectStops(node, [&] { ASSERT_TRUE(log.waitFor("waiting for a cort-tracker's configuration")) << log.text(); });
  EXPECT_EQ(node.summary().config_fingerprint, "");
}

TEST(NodeStop, ReplayNodeWaitingForSubscribers) {
  constexpr int kDomain = 204;
  const cort::testing::ShmCleanup cleanup(kDomain);
  const fs::path dir = cort::testing::scratchDir("node-stop-replay");
  cort::testing::makeScene(dir / "scene", 20, 5);
  SharedLog log;
  cort::tools::ReplayNodeOptions options;
  options.sequences.push_back({"scene", cort::app::InputFormat::Kitti, (dir / "scene" / "detections.txt").string(), "", ""});
  options.classes = cort::testing::syntheticClasses();
  options.domain = kDomain;
  options.wait_subscribers = 1;  // nobody subscribes: it waits
  options.wait_timeout_s = 600;
  options.log = &log.stream();
  cort::tools::ReplayNode node(options);
  expectStops(node, [&] { ASSERT_TRUE(log.waitFor("waiting for 1 subscriber")) << log.text(); });
  EXPECT_TRUE(node.summary().interrupted);
}

}  // namespace
