// cort-record takes any 64-bit frame number and stamp a TrackFrame carries: the lowest and
// highest int64 values, and a gap across the whole range, are written and counted, and the
// latency of a stamp at either end measured, without signed overflow (UBSan reported one for
// INT64_MAX; the UBSan build of this test shows it gone).
//
// DDS domain 224.

#include <signal.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/io/formats.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();

TEST(RecordFrameNumbers, TheWholeInt64RangeIsWrittenAndItsGapsCounted) {
  constexpr int kDomain = 224;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("record-frame-numbers");
  // --echo and --latency: every message's frame is printed and its stamp taken from now.
  ChildProcess record(std::string(CORT_RECORD_BIN) + " -q --echo --latency -o " + (dir / "out").string() +
                          domainArg(kDomain) + statsArg(dir / "record.json"),
                      dir / "record.log");
  const auto config = syntheticTrackerConfig();
  std::ostringstream low, high;  // the rows each file must hold
  {
    cort::dds::Participant participant("record_frame_numbers_test", kDomain);
    const auto published = cort::dds::pipelineConfig(config.tracker, config.mode);
    const std::uint64_t fingerprint = cort::config::configFingerprint(published);
    cort::dds::Writer<cort::msg::TrackerConfiguration, cort::msg::TrackerConfigurationPubSubType> configuration(
        participant, cort::dds::topic::kTrackerConfig, cort::dds::trackerConfigQos());
    ASSERT_TRUE(configuration.write(cort::dds::toConfigurationMessage(published, "record_frame_numbers_test")));
    cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(
        participant, cort::dds::topic::kTracks, cort::dds::tracksQos());
    ASSERT_TRUE(writer.waitForReaders(1, 30s)) << record.log();
    // Stamps at the ends of the range too: now - stamp_ns must not overflow either.
    const auto send = [&](const std::string& stream, std::int64_t frame, std::ostringstream& rows) {
      cort::FrameResult result;
      result.frame = frame;
      cort::TrackReport track;
      track.id = 1;
      track.state = cort::TrackState::Effective;
      track.box = {10, 20, 30, 60};
      track.score = 0.9f;
      result.tracks.push_back(track);
      auto message = cort::dds::toTracksMessage(result, stream, frame, false, config.tracker.output);
      message.config_fingerprint(fingerprint);
      ASSERT_TRUE(writer.write(message));
      cort::io::writeKittiResults(rows, frame, result.tracks, syntheticClasses());
    };
    // The lowest numbers, then a jump over the whole range to the highest.
    send("low", kMin, low);
    send("low", kMin + 1, low);
    send("low", kMax, low);
    // From the highest but one to the highest: consecutive, no gap.
    send("high", kMax - 1, high);
    send("high", kMax, high);
    ASSERT_TRUE(writer.waitForAcknowledgments(30s));
    ASSERT_TRUE(configuration.waitForReaders(1, 30s));
    ASSERT_TRUE(configuration.waitForAcknowledgments(30s));
  }
  record.signal(SIGINT);
  ASSERT_EQ(record.wait(20s), 0) << record.log();
  const auto stats = readStats(dir / "record.json");
  EXPECT_EQ(readFile(dir / "out" / "low.txt"), low.str());
  EXPECT_EQ(readFile(dir / "out" / "high.txt"), high.str());
  EXPECT_EQ(count(stats, "frames"), 5u) << stats.dump(1);
  EXPECT_EQ(count(stats, "gaps"), 1u);
  // kMin + 2 .. kMax - 1: 2^64 - 3 missing frames, counted in 64 unsigned bits.
  EXPECT_EQ(count(stats, "missing_frames"), std::numeric_limits<std::uint64_t>::max() - 2u) << stats.dump(1);
  EXPECT_EQ(stats["largest_gap"]["first"], kMin + 2);
  EXPECT_EQ(stats["largest_gap"]["last"], kMax - 1);
  EXPECT_EQ(record.log().find("runtime error"), std::string::npos) << record.log();  // UBSan's report
}

}  // namespace
