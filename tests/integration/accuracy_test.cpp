// The shipped presets' accuracy on the dev data, scored by cort-eval: the targets of
// docs/results.md as regression tests. Tracking is deterministic, so these are exact figures,
// not timing: a change that costs accuracy fails here.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "integration/run_command.hpp"

namespace fs = std::filesystem;

namespace {

const char* data() { return std::getenv("CORT_SHARED_DATA"); }

nlohmann::json evaluate(const std::string& benchmark, const std::string& gt, const fs::path& results,
                        const std::string& sequences) {
  const fs::path json = results.string() + ".json";
  const auto r = cort::testing::runCommand(std::string(CORT_EVAL_BIN) + " --benchmark " + benchmark + " --gt " + gt +
                                           " --tracker " + results.string() + " --sequences " + sequences +
                                           " -q --json " + json.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(cort::testing::readFile(json));
}

double score(const nlohmann::json& j, const std::string& cls, const char* family, const char* field) {
  return 100.0 * j["classes"][cls]["COMBINED_SEQ"][family][field].get<double>();
}

// The online part of a preset: what cort-tracker publishes on cort/tracks (docs/results.md,
// "Online"). The offline refinement is what cort-track adds for batch runs.
constexpr const char* kOnline =
    " --set offline.backfill_tentative=false --set offline.max_interpolation_gap=0 --set offline.min_track_hits=0";

bool haveKitti() { return data() && fs::is_directory(fs::path(data()) / "kitti" / "detections" / "pointrcnn"); }
bool haveMot() { return data() && fs::is_directory(fs::path(data()) / "mot15"); }

struct Dataset {
  std::string benchmark;
  fs::path input, gt;
  std::string sequences;
};

Dataset kittiDev() {
  return {"kitti", fs::path(data()) / "kitti" / "detections" / "pointrcnn", fs::path(data()) / "kitti",
          "0000,0002,0003,0004,0005,0007,0009,0011,0017,0020"};
}
Dataset mot15() {
  return {"mot", fs::path(data()) / "mot15", fs::path(data()) / "mot15",
          "ADL-Rundle-6,ETH-Bahnhof,KITTI-13,PETS09-S2L1,TUD-Stadtmitte"};
}

// cort-track (its default preset for the input) with `options`, scored by cort-eval; each
// class's HOTA, MOTA and IDSW printed.
nlohmann::json trackAndScore(const Dataset& d, const std::string& name, const std::string& options) {
  const fs::path out = cort::testing::scratchDir("accuracy-" + name) / "cort";
  const auto r = cort::testing::runCommand(std::string(CORT_TRACK_BIN) + " -q " + d.input.string() + options + " -o " +
                                           out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto j = evaluate(d.benchmark, d.gt.string(), out, d.sequences);
  std::cout << name << ":";
  for (const auto& [cls, scores] : j["classes"].items()) {
    std::cout << " " << cls << " HOTA " << score(j, cls, "HOTA", "HOTA") << " MOTA " << score(j, cls, "CLEAR", "MOTA")
              << " IDSW " << scores["COMBINED_SEQ"]["CLEAR"]["IDSW"] << ";";
  }
  std::cout << "\n";
  return j;
}

TEST(Accuracy, KittiPresetOnTheDevSplit) {
  if (!haveKitti()) GTEST_SKIP() << "KITTI data not found (CORT_SHARED_DATA=" << (data() ? data() : "unset") << ")";
  const auto j = trackAndScore(kittiDev(), "kitti", "");
  EXPECT_GE(score(j, "car", "HOTA", "HOTA"), 74.0);
  EXPECT_GE(score(j, "car", "CLEAR", "MOTA"), 80.0);
  EXPECT_GE(score(j, "pedestrian", "HOTA", "HOTA"), 43.0);
}

// Online, the targets (car HOTA 74, MOTA 80, pedestrian HOTA 43) are not reached
// (docs/results.md, "What the online targets need", says what they would take): these are the
// figures the online techniques reached, kept as a floor.
TEST(Accuracy, KittiPresetOnlineOnTheDevSplit) {
  if (!haveKitti()) GTEST_SKIP() << "KITTI data not found (CORT_SHARED_DATA=" << (data() ? data() : "unset") << ")";
  const auto j = trackAndScore(kittiDev(), "kitti-online", kOnline);
  EXPECT_GE(score(j, "car", "HOTA", "HOTA"), 73.4);
  EXPECT_GE(score(j, "car", "CLEAR", "MOTA"), 78.6);
  EXPECT_GE(score(j, "pedestrian", "HOTA", "HOTA"), 41.0);
}

TEST(Accuracy, MotPresetOnTheFiveMot15Sequences) {
  if (!haveMot()) GTEST_SKIP() << "MOT15 data not found (CORT_SHARED_DATA=" << (data() ? data() : "unset") << ")";
  const auto j = trackAndScore(mot15(), "mot", "");
  EXPECT_GE(score(j, "pedestrian", "HOTA", "HOTA"), 40.0);
  EXPECT_GE(score(j, "pedestrian", "CLEAR", "MOTA"), 49.0);
}

// The online targets, met (by a thin margin: docs/results.md has the split-half figures).
TEST(Accuracy, MotPresetOnlineOnTheFiveMot15Sequences) {
  if (!haveMot()) GTEST_SKIP() << "MOT15 data not found (CORT_SHARED_DATA=" << (data() ? data() : "unset") << ")";
  const auto j = trackAndScore(mot15(), "mot-online", kOnline);
  EXPECT_GE(score(j, "pedestrian", "HOTA", "HOTA"), 41.0);
  EXPECT_GE(score(j, "pedestrian", "CLEAR", "MOTA"), 53.0);
}

}  // namespace
