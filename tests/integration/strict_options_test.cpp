// Strict numbers on every command line, and writers that say when they cannot write:
//   - a numeric option that is NaN, infinite, negative where that means nothing, or beyond its
//     range exits 2 naming the option and the value (cort/app/option_checks.hpp), before any DDS
//     participant exists: `--idle-timeout nan` never timed out, `--speed inf` printed
//     "-2147483648 Hz", `--wait-solvers 1e300` overflowed a duration, `--count -1` wrapped;
//   - `--domain -1` (and CORT_DOMAIN_ID=-1) is refused rather than taken as "the default";
//   - --json, --csv, --stats and standard output on a full device (/dev/full) exit 1 naming the
//     file (cort/app/output_file.hpp, stats_file.hpp), where they used to exit 0.
//
// Only the cort-ping run creates a participant: CORT_DOMAIN_ID 223 is this test's.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using cort::testing::runCommand;

namespace {

// A scratch folder with a small synthetic scene (SCENE/detections.txt, SCENE/gt.txt), made once.
const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = cort::testing::scratchDir("strict-options");
    const auto r = runCommand(std::string(CORT_SYNTH_BIN) + " --frames 8 --output " + (d / "scene").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
  }();
  return dir;
}

std::string scene() { return (scratch() / "scene" / "detections.txt").string(); }

std::string run(const std::string& command) { return "CORT_DOMAIN_ID=223 " + command; }

struct BadOption {
  std::string binary;    // path
  std::string args;      // the arguments, with one bad value
  std::string expected;  // in the output
};

void PrintTo(const BadOption& b, std::ostream* out) { *out << fs::path(b.binary).filename().string() << " " << b.args; }

std::vector<BadOption> badOptions() {
  std::vector<BadOption> rows = {
      {CORT_SYNTH_BIN, "--output x --miss-rate nan", "--miss-rate: 'nan' is not a number in [0, 1]"},
      {CORT_SYNTH_BIN, "--output x --box-noise inf", "--box-noise: 'inf' is not a number >= 0"},
      {CORT_TRACK_BIN, "SCENE --threads -3", "--threads"},
  };
#ifdef CORT_TRACKER_BIN
  const std::string out = (scratch() / "out").string();
  const std::vector<BadOption> dds = {
      {CORT_TRACKER_BIN, "--idle-timeout nan", "--idle-timeout: 'nan' is not a number in [0, 1000000]"},
      {CORT_TRACKER_BIN, "--idle-timeout inf", "--idle-timeout: 'inf' is not a number in [0, 1000000]"},
      {CORT_TRACKER_BIN, "--idle-timeout -1", "--idle-timeout: '-1' is not a number in [0, 1000000]"},
      {CORT_TRACKER_BIN, "--wait-solvers 1e300", "--wait-solvers: '1e300' is not a number in [0, 1000000]"},
      {CORT_TRACKER_BIN, "--wait-timeout nan", "--wait-timeout: 'nan' is not a number in [0, 1000000]"},
      {CORT_TRACKER_BIN, "--frames -1", "--frames: '-1' is not a whole number >= 0"},
      {CORT_TRACKER_BIN, "--domain -1", "--domain: Value -1 not in range 0 to 232"},
      {CORT_TRACKER_BIN, "--stream-timeout nan", "--stream-timeout: 'nan' is not a number in [0, 604800]"},
      {CORT_TRACKER_BIN, "--stream-timeout 1e300", "--stream-timeout: '1e300' is not a number in [0, 604800]"},
      {CORT_TRACKER_BIN, "--max-frame-gap -1", "--max-frame-gap"},
      {CORT_RECORD_BIN, "-o " + out + " --stream-timeout inf", "--stream-timeout: 'inf' is not a number in [0, 604800]"},
      {CORT_RECORD_BIN, "-o " + out + " --idle-timeout nan", "--idle-timeout: 'nan' is not a number in [0, 1000000]"},
      {CORT_RECORD_BIN, "-o " + out + " --count -1", "--count: '-1' is not a whole number >= 0"},
      {CORT_RECORD_BIN, "-o " + out + " --expect-frames 18446744073709551616",
       "--expect-frames: '18446744073709551616' is not a whole number >= 0"},
      {CORT_RECORD_BIN, "-o " + out + " --domain -1", "--domain: Value -1 not in range 0 to 232"},
      {CORT_REPLAY_BIN, "SCENE --speed inf", "--speed: 'inf' is not a number in [0.001, 1000000]"},
      {CORT_REPLAY_BIN, "SCENE --speed nan", "--speed: 'nan' is not a number in [0.001, 1000000]"},
      {CORT_REPLAY_BIN, "SCENE --rate 1e300", "--rate: '1e300' is not a number in [0.001, 1000000]"},
      {CORT_REPLAY_BIN, "SCENE --wait-timeout nan", "--wait-timeout: 'nan' is not a number in [0, 1000000]"},
      {CORT_REPLAY_BIN, "SCENE --wait-subscribers -1", "--wait-subscribers"},
      {CORT_REPLAY_BIN, "SCENE --image-size -5x3", "--image-size must be WxH"},
      {CORT_REPLAY_BIN, "SCENE --domain -1", "--domain: Value -1 not in range 0 to 232"},
      {CORT_PING_BIN, "--rate inf", "--rate: 'inf' is not a number in [0, 1000000]"},
      {CORT_PING_BIN, "--rate nan", "--rate: 'nan' is not a number in [0, 1000000]"},
      {CORT_PING_BIN, "--domain -1", "--domain: Value -1 not in range 0 to 232"},
      {CORT_SOLVER_BIN, "--group Car --wait-config nan", "--wait-config: 'nan' is not a number in [0, 1000000]"},
      {CORT_SOLVER_BIN, "--group Car --domain -1", "--domain: Value -1 not in range 0 to 232"},
      {CORT_SUBSCRIBER_BIN, "--domain -1", "bad value '-1' for --domain"},
      {CORT_TRACKER_BIN, "--health-period nan", "--health-period: 'nan' is not a number in [0, 3600]"},
      {CORT_TRACKER_BIN, "--health-period -1", "--health-period: '-1' is not a number in [0, 3600]"},
      {CORT_RECORD_BIN, "-o " + out + " --health-period inf", "--health-period: 'inf' is not a number in [0, 3600]"},
      {CORT_STATUS_BIN, "--period 0", "--period: '0' is not a number in (0, 3600]"},
      {CORT_STATUS_BIN, "--wait nan", "--wait: 'nan' is not a number in [0, 1000000]"},
      {CORT_STATUS_BIN, "--max-processes 0", "--max-processes: Value 0 not in range 1 to 256"},
  };
  rows.insert(rows.end(), dds.begin(), dds.end());
#endif
  return rows;
}

class StrictOptions : public ::testing::TestWithParam<BadOption> {};

TEST_P(StrictOptions, ABadNumberExitsTwoNamingTheOptionAndValue) {
  std::string args = GetParam().args;
  if (const auto at = args.find("SCENE"); at != std::string::npos) args.replace(at, 5, scene());
  const auto r = runCommand(run(GetParam().binary + " " + args));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(GetParam().expected), std::string::npos) << r.output;
}

std::string rowName(const ::testing::TestParamInfo<BadOption>& info) {
  std::string n = fs::path(info.param.binary).filename().string() + "_" + std::to_string(info.index);
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(EveryNumericOption, StrictOptions, ::testing::ValuesIn(badOptions()), rowName);

#ifdef CORT_TRACKER_BIN
TEST(StrictOptions, ADomainIdFromTheEnvironmentIsCheckedToo) {
  for (const char* binary : {CORT_TRACKER_BIN, CORT_PING_BIN}) {
    const auto r = runCommand(std::string("CORT_DOMAIN_ID=-1 ") + binary);
    EXPECT_EQ(r.exit_code, 2) << binary << "\n" << r.output;
    EXPECT_NE(r.output.find("CORT_DOMAIN_ID='-1' is not a domain id in 0..232"), std::string::npos) << r.output;
  }
}
#endif

// --- writers on a full device --------------------------------------------------------------------

TEST(FullDevice, CortTrackStatsAndJsonExitOneNamingTheFile) {
  for (const char* option : {"--stats", "--json"}) {
    const auto r = runCommand(run(std::string(CORT_TRACK_BIN) + " " + scene() + " -c synthetic -q -o " +
                                  (scratch() / "track").string() + " " + option + " /dev/full"));
    EXPECT_EQ(r.exit_code, 1) << option << "\n" << r.output;
    EXPECT_NE(r.output.find("/dev/full"), std::string::npos) << r.output;
  }
}

TEST(FullDevice, CortEvalJsonAndCsvExitOneNamingTheFile) {
  // The scene's ground truth scored against its own cort-track result.
  const fs::path gt = scratch() / "gt", tracker = scratch() / "eval-tracker";
  fs::create_directories(gt);
  fs::copy_file(scratch() / "scene" / "gt.txt", gt / "scene.txt", fs::copy_options::overwrite_existing);
  auto r = runCommand(run(std::string(CORT_TRACK_BIN) + " " + scene() + " -c synthetic -q -o " +
                          (tracker / "scene.txt").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string eval = std::string(CORT_EVAL_BIN) + " --benchmark kitti --gt " + gt.string() + " --tracker " +
                           tracker.string() + " --sequences scene -q";
  r = runCommand(run(eval));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* option : {"--json", "--csv"}) {
    r = runCommand(run(eval + " " + option + " /dev/full"));
    EXPECT_EQ(r.exit_code, 1) << option << "\n" << r.output;
    EXPECT_NE(r.output.find("/dev/full: cannot write"), std::string::npos) << r.output;
  }
}

// Standard output alone on /dev/full; runCommand takes stderr.
std::string toFullStdout(const std::string& command) { return "{ " + command + " > /dev/full; }"; }

TEST(FullDevice, AFullStandardOutputExitsOne) {
  auto r = runCommand(toFullStdout(std::string(CORT_CONFIG_BIN) + " schema"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("standard output: write failed"), std::string::npos) << r.output;
  r = runCommand(toFullStdout(run(std::string(CORT_TRACK_BIN) + " " + scene() + " -c synthetic -o " +
                                  (scratch() / "track-stdout").string())));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("standard output: write failed"), std::string::npos) << r.output;
  r = runCommand(toFullStdout(run(std::string(CORT_TRACK_BIN) + " -c synthetic --print-config " + scene())));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("standard output: write failed"), std::string::npos) << r.output;
}

#ifdef CORT_PING_BIN
TEST(FullDevice, CortPingStatsExitsOneNamingTheFile) {
  const auto r = runCommand(run(std::string(CORT_PING_BIN) + " --count 1 --stats /dev/full"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("/dev/full: cannot write the --stats file"), std::string::npos) << r.output;
}
#endif

}  // namespace
