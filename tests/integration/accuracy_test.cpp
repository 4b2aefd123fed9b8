// The shipped presets' accuracy on the dev data, scored by cort-eval: the targets of
// docs/results.md as regression tests. Tracking is deterministic, so these are exact figures,
// not timing: a change that costs accuracy fails here.

#include <cstdlib>
#include <filesystem>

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

TEST(Accuracy, KittiPresetOnTheDevSplit) {
  if (!data() || !fs::is_directory(fs::path(data()) / "kitti" / "detections" / "pointrcnn")) {
    GTEST_SKIP() << "KITTI data not found (CORT_SHARED_DATA=" << (data() ? data() : "unset") << ")";
  }
  const fs::path out = cort::testing::scratchDir("accuracy-kitti") / "cort";
  const auto r = cort::testing::runCommand(std::string(CORT_TRACK_BIN) + " -q " +
                                           (fs::path(data()) / "kitti" / "detections" / "pointrcnn").string() +
                                           " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = evaluate("kitti", (fs::path(data()) / "kitti").string(), out,
                          "0000,0002,0003,0004,0005,0007,0009,0011,0017,0020");
  EXPECT_GE(score(j, "car", "HOTA", "HOTA"), 74.0);
  EXPECT_GE(score(j, "car", "CLEAR", "MOTA"), 80.0);
  EXPECT_GE(score(j, "pedestrian", "HOTA", "HOTA"), 43.0);
  std::cout << "car HOTA " << score(j, "car", "HOTA", "HOTA") << " MOTA " << score(j, "car", "CLEAR", "MOTA")
            << " IDSW " << j["classes"]["car"]["COMBINED_SEQ"]["CLEAR"]["IDSW"] << ", pedestrian HOTA "
            << score(j, "pedestrian", "HOTA", "HOTA") << "\n";
}

TEST(Accuracy, MotPresetOnTheFiveMot15Sequences) {
  if (!data() || !fs::is_directory(fs::path(data()) / "mot15")) {
    GTEST_SKIP() << "MOT15 data not found (CORT_SHARED_DATA=" << (data() ? data() : "unset") << ")";
  }
  const fs::path out = cort::testing::scratchDir("accuracy-mot") / "cort";
  const auto r = cort::testing::runCommand(std::string(CORT_TRACK_BIN) + " -q " +
                                           (fs::path(data()) / "mot15").string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = evaluate("mot", (fs::path(data()) / "mot15").string(), out,
                          "ADL-Rundle-6,ETH-Bahnhof,KITTI-13,PETS09-S2L1,TUD-Stadtmitte");
  EXPECT_GE(score(j, "pedestrian", "HOTA", "HOTA"), 40.0);
  EXPECT_GE(score(j, "pedestrian", "CLEAR", "MOTA"), 49.0);
  std::cout << "MOT15 HOTA " << score(j, "pedestrian", "HOTA", "HOTA") << " MOTA "
            << score(j, "pedestrian", "CLEAR", "MOTA") << "\n";
}

}  // namespace
