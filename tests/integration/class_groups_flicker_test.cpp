// Class groups against strict per-class splitting when classes flicker (issue 10's tests).
// cort-synth writes a Car/Van/Pedestrian scene whose Car and Van detections are reported as the
// other class 30% of the time; cort-track tracks it with the KITTI preset online per class, and
// with --groups Car+Van; cort-eval (KITTI) scores both against the scene's ground truth. Per class, a
// car's track loses every frame its detection is called a van (and a van track is born and
// dies); the group keeps one track and reports the voted class. So for cars the group gives fewer
// ID switches and a higher IDF1. Tracking is deterministic: the figures are exact (printed, and in
// docs/results.md "Class groups under class flicker").
//
// The same over DDS processes (cort-replay -> cort-tracker --groups -> cort-record, domains 78
// and 79, on the loopback profile): the recorded tracks score as the offline ones do. (On
// rendered pixels the motion detector's Pedestrian/Cyclist flicker gave no such gain: measured,
// docs/results.md.)

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

constexpr int kFrames = 300;
// The KITTI preset tracking online: every detection (the synthetic scores are 0.5..1, the
// preset's thresholds are PointRCNN's 0.89; recovery's first, as it may not exceed the
// detection threshold), no offline backfill or interpolation, which would fill a per-class
// track's flicker gaps after the fact.
const std::string kOnline =
    "--set recovery.min_score=0 --set detection.min_score=0 --set track.init_score=0 "
    "--set offline.max_interpolation_gap=0 --set offline.backfill_tentative=false";

struct Scores {
  double idf1, hota, mota;
  long idsw, ids;
};

// DIR/NAME/scene.txt scored for cars against DIR/gt (cort-eval, KITTI).
Scores score(const fs::path& dir, const std::string& name) {
  const fs::path out = dir / name;
  const auto eval = runCommand(std::string(CORT_EVAL_BIN) + " --benchmark kitti --gt " + (dir / "gt").string() +
                               " --tracker " + out.string() + " -q --json " + (out / "eval.json").string());
  EXPECT_EQ(eval.exit_code, 0) << eval.output;
  const nlohmann::json car = nlohmann::json::parse(readFile(out / "eval.json"))["classes"]["car"]["COMBINED_SEQ"];
  Scores s{100 * car["Identity"]["IDF1"].get<double>(), 100 * car["HOTA"]["HOTA"].get<double>(),
           100 * car["CLEAR"]["MOTA"].get<double>(), car["CLEAR"]["IDSW"].get<long>(),
           car["Count"]["IDs"].get<long>()};
  std::cout << name << ": car IDF1 " << s.idf1 << " HOTA " << s.hota << " MOTA " << s.mota << " IDSW " << s.idsw
            << " ids " << s.ids << "\n";
  return s;
}

// cort-track on DIR/scene with `options` into DIR/NAME, scored.
Scores trackAndScore(const fs::path& dir, const std::string& name, const std::string& options) {
  const fs::path out = dir / name;
  fs::create_directories(out);
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + (dir / "scene" / "detections.txt").string() +
                                " -c kitti " + kOnline + " -q " + options + " -o " + (out / "scene.txt").string());
  EXPECT_EQ(track.exit_code, 0) << track.output;
  return score(dir, name);
}

// The same over DDS: cort-replay of DIR/scene -> cort-tracker with `options` -> cort-record into
// DIR/NAME (stream 'scene': DIR/NAME/scene.txt), scored.
Scores trackOverDdsAndScore(const fs::path& dir, const std::string& name, const std::string& options, int domain) {
  const fs::path out = dir / name;
  ShmCleanup cleanup(domain);
  const std::string frames = std::to_string(kFrames);
  ChildProcess record(std::string(CORT_RECORD_BIN) + " -q -o " + out.string() + " --expect-frames " + frames +
                          domainArg(domain) + statsArg(dir / (name + "-record.json")),
                      dir / (name + "-record.log"));
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -q -c kitti " + kOnline + " " + options +
                           " --wait-subscribers 1 --wait-timeout 30 --frames " + frames + domainArg(domain),
                       dir / (name + "-tracker.log"));
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + (dir / "scene" / "detections.txt").string() +
                                 " -c kitti -q --max-speed --wait-timeout 30" + domainArg(domain));
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(count(readStats(dir / (name + "-record.json")), "frames"), static_cast<std::uint64_t>(kFrames));
  return score(dir, name);
}

// DIR/scene (the flickering scene) and DIR/gt (its ground truth, KITTI layout).
void writeScene(const fs::path& dir) {
  const auto synth = runCommand(std::string(CORT_SYNTH_BIN) + " --classes Car,Van,Pedestrian --objects 4,2,3 --frames " +
                                std::to_string(kFrames) + " --flicker Car:Van,Van:Car --flicker-rate 0.3 "
                                "--embedding-dim 0 --seed 7 --output " + (dir / "scene").string());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  fs::create_directories(dir / "gt");
  fs::copy_file(dir / "scene" / "gt.txt", dir / "gt" / "scene.txt", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "gt" / "evaluate_tracking.seqmap.training") << "scene empty 0 " << kFrames << "\n";
}

// The group keeps more identities than per-class splitting, by far.
void expectGroupKeepsMoreIdentities(const Scores& per_class, const Scores& grouped) {
  EXPECT_LT(grouped.idsw, per_class.idsw);
  EXPECT_LT(grouped.ids, per_class.ids);
  EXPECT_GT(grouped.idf1, per_class.idf1 + 10.0);
  EXPECT_GT(grouped.hota, per_class.hota + 10.0);
}

TEST(ClassGroupsUnderFlicker, ACarVanGroupKeepsMoreIdentitiesThanPerClassSplitting) {
  const fs::path dir = scratchDir("class-groups-flicker");
  writeScene(dir);
  const Scores per_class = trackAndScore(dir, "per-class", "--groups per-class");
  const Scores grouped = trackAndScore(dir, "car-van", "--groups Car+Van");
  // Measured: per class IDF1 63.3, HOTA 49.8, IDSW 7, 13 ids; Car+Van IDF1 80.3, HOTA 73.1,
  // IDSW 2, 9 ids (the scene has 7 cars).
  expectGroupKeepsMoreIdentities(per_class, grouped);
}

TEST(ClassGroupsUnderFlicker, OverDdsProcessesTheGroupKeepsMoreIdentitiesToo) {
  const fs::path dir = scratchDir("class-groups-flicker-dds");
  writeScene(dir);
  const Scores per_class = trackOverDdsAndScore(dir, "per-class", "--groups per-class", 78);
  const Scores grouped = trackOverDdsAndScore(dir, "car-van", "--groups Car+Van", 79);
  expectGroupKeepsMoreIdentities(per_class, grouped);
}

}  // namespace
