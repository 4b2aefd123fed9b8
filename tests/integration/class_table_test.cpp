// Detections say which class table their class ids index (DetectionFrame.class_names), and the
// tracker refuses a table that is not its own instead of tracking relabelled data: a MOT sequence
// replayed with cort-replay's default rule (the mot preset: [pedestrian]) into a cort-tracker run
// with the kitti preset is reported once, naming both tables and the preset to use, and nothing
// is tracked; with -c mot the pipeline gives cort-track's file. (A publisher that sends no table,
// the Cyclone peer, is tracked with the tracker's classes: cyclone_interop_test.)
//
// The MOT sequence is made here from a cort-synth scene, so the test needs no dataset.
// Domains 186, 187.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/io/formats.hpp"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = cort::testing::ChildProcess;

// dir/TINY/det/det.txt: a MOTChallenge sequence (1-based frames, no classes) of a synthetic scene.
struct MotSequence {
  fs::path folder;
  std::size_t frames = 0;  // as the MOT reader gives them (up to the last frame with a row)
};
MotSequence makeMotSequence(const fs::path& dir, int frames) {
  auto seq = makeScene(dir / "scene", frames, 41);
  for (cort::Frame& f : seq.frames) f.number += 1;
  const fs::path folder = dir / "TINY";
  fs::create_directories(folder / "det");
  {
    std::ofstream out(folder / "det" / "det.txt");
    cort::io::writeMotDetections(out, seq);
  }
  return {folder, cort::io::readMotDetections((folder / "det" / "det.txt").string(), 0).frames.size()};
}

TEST(ClassTable, AMismatchedClassTableIsReportedAndNothingTracked) {
  constexpr int kDomain = 186;
  const fs::path dir = scratchDir("class-table-mismatch");
  const MotSequence sequence = makeMotSequence(dir, 60);
  ASSERT_GT(sequence.frames, 50u);
  // The tracker with its default (kitti); it ends a few seconds after its last input.
  Child tracker(std::string(CORT_TRACKER_BIN) + " --idle-timeout 2" + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + sequence.folder.string() +
                                 " -q --max-speed --wait-timeout 30" + domainArg(kDomain) + statsArg(dir / "replay.json"));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(count(readStats(dir / "replay.json"), "frames"), sequence.frames);
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();

  const auto stats = readStats(dir / "tracker.json");
  EXPECT_EQ(count(stats, "frames"), 0u) << "no frame tracked with the wrong classes";
  EXPECT_EQ(count(stats, "invalid_frames"), sequence.frames);
  EXPECT_EQ(count(stats, "class_table_mismatches"), sequence.frames);
  const std::string log = tracker.log();
  const std::string error =
      "cort/detections stream 'TINY' frame 1: class table [pedestrian] differs from the tracker's [Car, Van, Truck, "
      "Pedestrian, Person, Cyclist, Tram, Misc]; run cort-tracker with the publisher's configuration (-c mot)";
  EXPECT_NE(log.find(error), std::string::npos) << log;
  EXPECT_EQ(log.find("class table", log.find(error) + error.size()), std::string::npos) << "once per stream\n" << log;
}

TEST(ClassTable, TheSameTableGivesCortTracksFile) {
  constexpr int kDomain = 187;
  const fs::path dir = scratchDir("class-table-match");
  const MotSequence sequence = makeMotSequence(dir, 60);
  const std::string frames = std::to_string(sequence.frames);
  // cort-track picks the mot preset for MOT input, as cort-replay does; its offline refinement
  // (backfill, interpolation) is batch-only and not the service's, so it is off here.
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + sequence.folder.string() +
                                " --set offline.backfill_tentative=false --set offline.max_interpolation_gap=0 -q -o " +
                                (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string expected = readFile(dir / "track.txt");
  ASSERT_FALSE(expected.empty());

  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + " --format mot --expect-frames " + frames +
                   domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c mot --wait-subscribers 1 --wait-timeout 30 --frames " + frames +
                    domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + sequence.folder.string() +
                                 " -q --max-speed --wait-timeout 30" + domainArg(kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(count(readStats(dir / "tracker.json"), "invalid_frames"), 0u) << tracker.log();
  EXPECT_EQ(readFile(dir / "out" / "TINY.txt"), expected) << tracker.log() << record.log();
}

}  // namespace
