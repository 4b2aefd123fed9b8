// Class groups against strict per-class splitting when classes flicker (issue 10's tests).
// cort-synth writes a Car/Van/Pedestrian scene whose Car and Van detections are reported as the
// other class 30% of the time; cort-track tracks it with the KITTI preset online per class, and
// with --groups Car+Van; cort-eval (KITTI) scores both against the scene's ground truth. Per class, a
// car's track loses every frame its detection is called a van (and a van track is born and
// dies); the group keeps one track and reports the voted class. So for cars the group gives fewer
// ID switches and a higher IDF1. Tracking is deterministic: the figures are exact (printed, and in
// docs/results.md "Class groups under class flicker").

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace cort::testing;

namespace {

constexpr int kFrames = 300;
// The KITTI preset tracking online: every detection (the synthetic scores are 0.5..1, the
// preset's thresholds are PointRCNN's 0.9), no offline backfill or interpolation, which would
// fill a per-class track's flicker gaps after the fact.
const std::string kOnline =
    "--set detection.min_score=0 --set track.init_score=0 --set offline.max_interpolation_gap=0 "
    "--set offline.backfill_tentative=false";

struct Scores {
  double idf1, hota, mota;
  long idsw, ids;
};

// cort-track on DIR/scene with `options`, scored against DIR/scene/gt.txt.
Scores trackAndScore(const fs::path& dir, const std::string& name, const std::string& options) {
  const fs::path out = dir / name;
  fs::create_directories(out);
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + (dir / "scene" / "detections.txt").string() +
                                " -c kitti " + kOnline + " -q " + options + " -o " + (out / "scene.txt").string());
  EXPECT_EQ(track.exit_code, 0) << track.output;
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

TEST(ClassGroupsUnderFlicker, ACarVanGroupKeepsMoreIdentitiesThanPerClassSplitting) {
  const fs::path dir = scratchDir("class-groups-flicker");
  const auto synth = runCommand(std::string(CORT_SYNTH_BIN) + " --classes Car,Van,Pedestrian --objects 4,2,3 --frames " +
                                std::to_string(kFrames) + " --flicker Car:Van,Van:Car --flicker-rate 0.3 "
                                "--embedding-dim 0 --seed 7 --output " + (dir / "scene").string());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  fs::create_directories(dir / "gt");
  fs::copy_file(dir / "scene" / "gt.txt", dir / "gt" / "scene.txt", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "gt" / "evaluate_tracking.seqmap.training") << "scene empty 0 " << kFrames << "\n";

  const Scores per_class = trackAndScore(dir, "per-class", "--groups per-class");
  const Scores grouped = trackAndScore(dir, "car-van", "--groups Car+Van");
  // Measured: per class IDF1 63.3, HOTA 49.8, IDSW 7, 13 ids; Car+Van IDF1 80.3, HOTA 73.1,
  // IDSW 2, 9 ids (the scene has 7 cars).
  EXPECT_LT(grouped.idsw, per_class.idsw);
  EXPECT_LT(grouped.ids, per_class.ids);
  EXPECT_GT(grouped.idf1, per_class.idf1 + 10.0);
  EXPECT_GT(grouped.hota, per_class.hota + 10.0);
}

}  // namespace
