// The conventions every CORT binary follows, checked binary by binary (one row each):
//   --version exits 0 and prints "<tool> <version>", the version the build was configured with;
//   --help exits 0 and lists --version;
//   an unknown option exits 2 naming it, a bad option value exits 2;
//   a missing input (or configuration) file exits 1 with a message naming it;
//   an unwritable --stats file exits 1 naming it, before any work is done;
// and the --stats JSON carries the tool and the version.
//
// None of these runs creates a DDS participant (the errors come first); CORT_DOMAIN_ID is set
// to 150, this test's domain, all the same.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using cort::testing::readFile;
using cort::testing::runCommand;

namespace {

struct Binary {
  std::string name;
  std::string path;
  std::string required;      // the arguments it cannot run without
  std::string bad_value;     // arguments with one bad option value
  std::string missing_file;  // arguments naming a file that does not exist (empty: takes none)
  std::string stats_args;    // valid arguments for a --stats run (empty: no --stats)
};

void PrintTo(const Binary& b, std::ostream* out) { *out << b.name; }

// A scratch folder with a small synthetic scene (SCENE/detections.txt), made once.
const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = cort::testing::scratchDir("cli-conventions");
    const auto r = runCommand(std::string(CORT_SYNTH_BIN) + " --frames 5 --output " + (d / "scene").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
  }();
  return dir;
}

// Five rendered frames (FRAMES/img1), for cort-detector, made once.
std::string renderedFrames() {
  static const std::string dir = [] {
    const fs::path d = scratch() / "rendered";
    const auto r = runCommand(std::string(CORT_SYNTH_BIN) + " --frames 5 --width 64 --height 48 --render png --output " +
                              d.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return (d / "img1").string();
  }();
  return dir;
}

std::vector<Binary> binaries() {
  const std::string scene = (scratch() / "scene" / "detections.txt").string();
  const std::string out = (scratch() / "out").string();
  std::vector<Binary> b = {
      {"cort-track", CORT_TRACK_BIN, scene, scene + " --threads -3", "/nonexistent/dets.txt",
       scene + " -c synthetic -q -o " + out},
      {"cort-eval", CORT_EVAL_BIN, "--benchmark kitti --gt x --tracker y", "--benchmark nope --gt x --tracker y",
       "--benchmark kitti --gt /nonexistent/gt --tracker /nonexistent/trk", ""},
      {"cort-synth", CORT_SYNTH_BIN, "--output " + out, "--output " + out + " --frames 0",
       "--output /proc/nonexistent/scene", ""},
  };
#ifdef CORT_BENCH_BIN
  b.push_back({"cort-bench", CORT_BENCH_BIN, "", "--benchmark_repetitions=abc", "", ""});
#endif
#ifdef CORT_TRACKER_BIN
  const std::vector<Binary> dds = {
      {"cort-replay", CORT_REPLAY_BIN, scene, scene + " --speed 0", "/nonexistent/dets.txt --wait-subscribers 0",
       scene + " -c synthetic --wait-subscribers 0"},
      {"cort-record", CORT_RECORD_BIN, "-o " + out, "-o " + out + " --format csv", "", "-o " + out},
      {"cort-tracker", CORT_TRACKER_BIN, "", "--domain 300", "-c /nonexistent/config.yaml", "-c synthetic"},
      {"cort-solver", CORT_SOLVER_BIN, "--group Car", "--group Car --domain 300", "--group Car -c /nonexistent/config.yaml",
       "--group Car -c synthetic"},
      {"cort-ping", CORT_PING_BIN, "", "--count 0", "", "--count 1"},
      {"cort-track-subscriber", CORT_SUBSCRIBER_BIN, "", "--count abc", "", ""},
      {"cort-detector", CORT_DETECTOR_BIN, renderedFrames() + " --wait-subscribers 0",
       renderedFrames() + " --min-area -1", "/nonexistent/frames --wait-subscribers 0",
       renderedFrames() + " -c synthetic --wait-subscribers 0"},
      {"cort-reid", CORT_REID_BIN, "", "--stripes 0", "-c /nonexistent/reid.yaml", "-q"},
      {"cort-status", CORT_STATUS_BIN, "--once", "--once --period 0", "", ""},
  };
  b.insert(b.end(), dds.begin(), dds.end());
#endif
  return b;
}

std::string run(const Binary& b, const std::string& args) { return "CORT_DOMAIN_ID=150 " + b.path + " " + args; }

class CliConventions : public ::testing::TestWithParam<Binary> {};

TEST_P(CliConventions, VersionPrintsTheVersionAndExitsZero) {
  const auto r = runCommand(run(GetParam(), "--version"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, GetParam().name + " " + CORT_VERSION + "\n");
}

TEST_P(CliConventions, HelpExitsZeroAndListsVersion) {
  const auto r = runCommand(run(GetParam(), "--help"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--version"), std::string::npos) << r.output;
}

TEST_P(CliConventions, AnUnknownOptionExitsTwo) {
  const auto r = runCommand(run(GetParam(), GetParam().required + " --no-such-option"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no-such-option"), std::string::npos) << r.output;
}

TEST_P(CliConventions, ABadValueExitsTwo) {
  const auto r = runCommand(run(GetParam(), GetParam().bad_value));
  EXPECT_EQ(r.exit_code, 2) << GetParam().bad_value << "\n" << r.output;
}

std::vector<Binary> where(bool (*keep)(const Binary&)) {
  std::vector<Binary> out;
  for (const Binary& b : binaries())
    if (keep(b)) out.push_back(b);
  return out;
}

std::string rowName(const ::testing::TestParamInfo<Binary>& info) {
  std::string n = info.param.name;
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(EveryBinary, CliConventions, ::testing::ValuesIn(binaries()), rowName);

// The binaries that read input or configuration files.
class CliInputFiles : public ::testing::TestWithParam<Binary> {};

TEST_P(CliInputFiles, AMissingFileExitsOneAndNamesIt) {
  const Binary& b = GetParam();
  const auto r = runCommand(run(b, b.missing_file));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string named = b.missing_file.substr(b.missing_file.find("/nonexistent"));
  EXPECT_NE(r.output.find(named.substr(0, named.find(' '))), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(ReadingFiles, CliInputFiles,
                         ::testing::ValuesIn(where([](const Binary& b) { return !b.missing_file.empty(); })), rowName);

// The processes that write --stats.
class CliStatsFile : public ::testing::TestWithParam<Binary> {};

TEST_P(CliStatsFile, AnUnwritableStatsFileExitsOneBeforeAnyWork) {
  const Binary& b = GetParam();
  const auto r = runCommand(run(b, b.stats_args + " --stats /nonexistent/stats.json"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/stats.json"), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(WritingStats, CliStatsFile,
                         ::testing::ValuesIn(where([](const Binary& b) { return !b.stats_args.empty(); })), rowName);

TEST(StatsJson, CarriesTheToolAndTheVersion) {
  const fs::path json = scratch() / "track.json";
  const auto r = runCommand(std::string(CORT_TRACK_BIN) + " " + (scratch() / "scene" / "detections.txt").string() +
                            " -c synthetic -q -o " + (scratch() / "track").string() + " --stats " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto stats = nlohmann::json::parse(readFile(json));
  EXPECT_EQ(stats["tool"], "cort-track");
  EXPECT_EQ(stats["version"], CORT_VERSION);
  ASSERT_EQ(stats["modes"].size(), 1u);
  EXPECT_EQ(stats["modes"][0]["frames"], 5);
}

}  // namespace
