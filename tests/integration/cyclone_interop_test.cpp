// Another vendor's DDS talks to CORT. cort-cyclone-peer is written against Eclipse Cyclone DDS's C
// API and the C types Cyclone's idlc generates from idl/cort.idl, nothing of CORT's Fast DDS code:
//  - cort-replay -> cort-tracker -> cort-cyclone-peer subscribe writes cort-track's result file
//    byte for byte, every one of the sample's 200 frames, IoU-only and with embeddings;
//  - cort-cyclone-peer publish -> cort-tracker -> cort-record writes cort-track's file for the
//    same detections (IoU-only: the peer publishes no embeddings).
//
// Traffic stays on loopback, with or without a private network namespace: the Fast DDS processes
// run under deploy/dds/loopback.xml (UDPv4 on 127.0.0.1, unicast discovery) and Cyclone under
// services/examples/cyclone_peer/cyclonedds-loopback.xml; both sides find each other at the RTPS
// well-known ports (docs/dds-interface.md, "Talking to CORT from another DDS").
// Start-up is ordered by matching, never by sleeping: cort-tracker --wait-subscribers 1 waits for
// the track reader (cort-cyclone-peer or cort-record), cort-replay and cort-cyclone-peer publish
// wait for the tracker's detections reader, and test (a) waits for the peer's line saying it
// matched the tracker's writer. Domains 170-173.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using cort::testing::ChildProcess;
using cort::testing::domainArg;
using cort::testing::kSampleFrames;
using cort::testing::readFile;
using cort::testing::runCommand;
using cort::testing::sample;
using cort::testing::waitForLog;

namespace {

const std::string kClasses = "Car,Pedestrian,Cyclist";  // the synthetic preset's classes, in order

std::string peer() { return std::string(CORT_CYCLONE_PEER_BIN) + " --classes " + kClasses; }

// Every process this test starts inherits the loopback configuration of both vendors: Fast DDS's
// is deploy/dds/loopback.xml (FASTRTPS_DEFAULT_PROFILES_FILE, set for every test by CMake).
class CycloneInterop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_NE(std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"), nullptr) << "run under ctest (deploy/dds/loopback.xml)";
    const fs::path cyclone = fs::path(CORT_SOURCE_DIR) / "services/examples/cyclone_peer/cyclonedds-loopback.xml";
    ::setenv("CYCLONEDDS_URI", ("file://" + cyclone.string()).c_str(), 1);
  }
};

// (a) for one input: the sample's detections, with its embeddings when `embeddings`, and
// `settings` (--set ...) given to cort-track and cort-tracker alike, never to the peer.
void expectCycloneSubscriberGetsCortTracksFile(int domain, bool embeddings, const std::string& settings = "") {
  const fs::path dir = cort::testing::scratchDir("cyclone-subscribe-" + std::to_string(domain));
  const std::string input = (sample() / "detections.txt").string() + " -c synthetic" +
                            (embeddings ? " -e " + (sample() / "embeddings.csv").string() : std::string());
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + input + settings + " -q -o " +
                                (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;

  const std::string frames = std::to_string(kSampleFrames);
  ChildProcess subscriber(peer() + domainArg(domain) + " subscribe -o " + (dir / "peer.txt").string() + " --frames " +
                              frames,
                          dir / "peer.log");
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic" + settings +
                           " --lossless --wait-subscribers 1 --wait-timeout 30 " +
                           (embeddings ? "--embeddings --join-wait-ms 2000 " : "") + "--frames " + frames +
                           domainArg(domain),
                       dir / "tracker.log");
  // The tracker's side of the match is --wait-subscribers; the peer's side is this line. With both,
  // the peer gets the tracker's first frame (Cyclone skips what a writer sent before it matched).
  ASSERT_TRUE(waitForLog(subscriber, "1 cort/tracks writer(s) matched", 30s)) << subscriber.log() << tracker.log();
  const auto replay =
      runCommand(std::string(CORT_REPLAY_BIN) + " " + input + " -q --max-speed --wait-timeout 30" + domainArg(domain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("published " + frames + " frames"), std::string::npos) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(subscriber.wait(60s), 0) << subscriber.log();

  const std::string tracker_log = tracker.log();
  EXPECT_NE(tracker_log.find("frames " + frames + "\n"), std::string::npos) << tracker_log;
  EXPECT_NE(tracker_log.find("iou_only_late 0\n"), std::string::npos) << tracker_log;
  EXPECT_NE(tracker_log.find("lost 0\n"), std::string::npos) << tracker_log;
  // The last subscriber acknowledged everything before the tracker exited.
  EXPECT_EQ(tracker_log.find("warning"), std::string::npos) << tracker_log;
  EXPECT_NE(subscriber.log().find("recorded synthetic: " + frames + " frames"), std::string::npos) << subscriber.log();
  const std::string expected = readFile(dir / "track.txt");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(readFile(dir / "peer.txt"), expected) << subscriber.log();
}

}  // namespace

TEST_F(CycloneInterop, PeerHelpVersionAndExitCodes) {
  const auto help = runCommand(std::string(CORT_CYCLONE_PEER_BIN) + " --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"subscribe", "publish", "--classes", "--domain", "CYCLONEDDS_URI", "docs/dds-interface.md"})
    EXPECT_NE(help.output.find(word), std::string::npos) << word;
  const auto version = runCommand(std::string(CORT_CYCLONE_PEER_BIN) + " --version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.output.find(std::string("cort-cyclone-peer ") + CORT_VERSION), std::string::npos) << version.output;

  EXPECT_EQ(runCommand(std::string(CORT_CYCLONE_PEER_BIN)).exit_code, 2);                  // no mode
  EXPECT_EQ(runCommand(peer() + " publish").exit_code, 2);                                 // no input
  EXPECT_EQ(runCommand(peer() + " subscribe").exit_code, 2);                               // no -o
  EXPECT_EQ(runCommand(peer() + " subscribe -o x --domain 300").exit_code, 2);             // domain out of range
  EXPECT_EQ(runCommand(std::string(CORT_CYCLONE_PEER_BIN) + " publish x.txt").exit_code, 2);  // no --classes

  // Bad input names the file and line, before any DDS entity exists.
  const fs::path dir = cort::testing::scratchDir("cyclone-peer-cli");
  cort::testing::writeFile(dir / "bad.txt",
                           "0 -1 Car -1 -1 -10 1 2 30 40 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n"
                           "1 -1 Truck -1 -1 -10 1 2 30 40 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n");
  const auto bad = runCommand(peer() + " publish " + (dir / "bad.txt").string() + " --wait-subscribers 0");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("bad.txt:2"), std::string::npos) << bad.output;
  const auto missing = runCommand(peer() + " publish " + (dir / "missing.txt").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("missing.txt"), std::string::npos) << missing.output;
}

// (a) A Cyclone DDS subscriber of cort/tracks writes cort-track's result file, IoU-only.
TEST_F(CycloneInterop, CycloneSubscriberWritesCortTracksFile) { expectCycloneSubscriberGetsCortTracksFile(170, false); }

// (a) The same with embeddings joined by the tracker (stage 2 runs on every frame).
TEST_F(CycloneInterop, CycloneSubscriberWritesCortTracksFileWithEmbeddings) {
  expectCycloneSubscriberGetsCortTracksFile(171, true);
}

// (a) Another output policy, set on the tracker only: the peer follows Track.reported, so it
// writes the dead-reckoned rows too without being told.
TEST_F(CycloneInterop, CycloneSubscriberFollowsTheTrackersOutputPolicy) {
  expectCycloneSubscriberGetsCortTracksFile(173, false, " --set output.dead_reckoned=true");
}

// (b) A Cyclone DDS publisher's detections are tracked and recorded as cort-track tracks them.
TEST_F(CycloneInterop, CyclonePublisherIsTrackedAndRecordedAsCortTrack) {
  constexpr int kDomain = 172;
  const fs::path dir = cort::testing::scratchDir("cyclone-publish");
  const std::string detections = (sample() / "detections.txt").string();
  const auto track =
      runCommand(std::string(CORT_TRACK_BIN) + " " + detections + " -c synthetic -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;

  const std::string frames = std::to_string(kSampleFrames);
  ChildProcess record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + " --expect-frames " +
                          frames + domainArg(kDomain),
                      dir / "record.log");
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --lossless --wait-subscribers 1 --wait-timeout 30 "
                                                       "--frames " +
                           frames + domainArg(kDomain),
                       dir / "tracker.log");
  // The peer waits for the tracker's detections reader, which the tracker creates once the
  // recorder listens.
  const auto publish = runCommand(peer() + domainArg(kDomain) + " publish " + detections +
                                  " --stream synthetic --max-speed --wait-timeout 30");
  ASSERT_EQ(publish.exit_code, 0) << publish.output << tracker.log();
  EXPECT_NE(publish.output.find("1 cort/detections reader(s) matched"), std::string::npos) << publish.output;
  EXPECT_NE(publish.output.find("published " + frames + " frames"), std::string::npos) << publish.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();

  const std::string tracker_log = tracker.log();
  EXPECT_NE(tracker_log.find("frames " + frames + "\n"), std::string::npos) << tracker_log;
  EXPECT_NE(tracker_log.find("invalid_frames 0\n"), std::string::npos) << tracker_log;
  EXPECT_NE(tracker_log.find("lost 0\n"), std::string::npos) << tracker_log;
  EXPECT_NE(record.log().find("recorded " + frames + " messages"), std::string::npos) << record.log();
  const std::string expected = readFile(dir / "track.txt");
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(readFile(dir / "out" / "synthetic.txt"), expected) << record.log() << tracker_log;
}
