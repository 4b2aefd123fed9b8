// cort-track as a user runs it: options, layouts, errors and exit codes.

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/io/formats.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using cort::testing::readFile;
using cort::testing::runCommand;
using cort::testing::writeFile;

namespace {

std::string trackCmd(const std::string& args) { return std::string(CORT_TRACK_BIN) + " " + args; }

// A small synthetic KITTI-layout sequence with embeddings, made by cort-synth.
fs::path makeScene(const fs::path& dir, int seed, int frames = 60) {
  const auto r = runCommand(std::string(CORT_SYNTH_BIN) + " --frames " + std::to_string(frames) + " --seed " +
                            std::to_string(seed) + " --output " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir;
}

TEST(CortTrackCli, HelpDescribesLayoutsAndOptions) {
  const auto r = runCommand(trackCmd("--help"));
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"kitti", "mot", "pointrcnn", "--config", "--threads", "--groups", "--mode",
                           "--embeddings", "--output", "iou-only", "monolithic"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
  }
}

TEST(CortTrackCli, BadOptionsExitTwo) {
  EXPECT_EQ(runCommand(trackCmd("--no-such-option x")).exit_code, 2);
  EXPECT_EQ(runCommand(trackCmd("")).exit_code, 2);  // INPUT is required
}

TEST(CortTrackCli, MissingInputNamesThePath) {
  const auto r = runCommand(trackCmd("/nonexistent/dets.txt"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/dets.txt"), std::string::npos) << r.output;
}

TEST(CortTrackCli, MalformedRowNamesFileAndLine) {
  const fs::path dir = cort::testing::scratchDir("cli-bad");
  writeFile(dir / "seq.txt",
            "0 -1 Car 0 0 -10 10 10 50 50 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n"
            "1 -1 Car 0 0 -10 10 10 nan 50 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n");
  auto r = runCommand(trackCmd((dir / "seq.txt").string() + " -o " + (dir / "out.txt").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find((dir / "seq.txt").string() + ":2:"), std::string::npos) << r.output;

  writeFile(dir / "seq2.txt", "0 -1 Zeppelin 0 0 -10 10 10 50 50 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n");
  r = runCommand(trackCmd((dir / "seq2.txt").string() + " -o " + (dir / "out.txt").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("Zeppelin"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(":1:"), std::string::npos) << r.output;
}

// A finite but absurd box is refused at its line (the core's rule, cort/geometry/box_check.hpp),
// and a frame over a configured limit names the file and the frame: before, the first failed
// later with "cost(0, 4) is NaN" and the second with "cort-track: error: std::bad_alloc".
TEST(CortTrackCli, HugeBoxesAndFramesOverALimitNameFileAndLineOrFrame) {
  const fs::path dir = cort::testing::scratchDir("cli-limits");
  const std::string row = " -1 Car 0 0 -10 10 10 50 50 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n";
  writeFile(dir / "huge.txt", "0" + row + "1" + row + "2 -1 Car 0 0 -10 10 10 1e200 50 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n");
  auto r = runCommand(trackCmd((dir / "huge.txt").string() + " -q -o " + (dir / "out.txt").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "huge.txt").string() + ":3: column 9 (x2): '1e200' is outside [-1e+09, 1e+09] (box coordinates)"),
            std::string::npos)
      << r.output;

  std::string text;
  for (int frame = 0; frame < 3; ++frame)
    for (int i = 0; i < (frame == 1 ? 7 : 2); ++i) {
      const int x = 100 * i;
      text += std::to_string(frame) + " -1 Car 0 0 -10 " + std::to_string(x) + " 10 " + std::to_string(x + 40) +
              " 50 -1 -1 -1 -1000 -1000 -1000 -10 0.9\n";
    }
  writeFile(dir / "crowd.txt", text);
  r = runCommand(trackCmd((dir / "crowd.txt").string() + " -q -c synthetic --set limits.max_detections=6 -o " +
                          (dir / "out.txt").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("cort-track: error: " + (dir / "crowd.txt").string() +
                          ": frame 1: 7 detections, more than limits.max_detections (6)"),
            std::string::npos)
      << r.output;
  r = runCommand(trackCmd((dir / "crowd.txt").string() + " -q -c synthetic --set limits.max_cost_cells=10 -o " +
                          (dir / "out.txt").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "crowd.txt").string() +
                          ": frame 1, class group Car: 2 tracks x 7 detections = 14 cost-matrix cells, more than "
                          "limits.max_cost_cells (10)"),
            std::string::npos)
      << r.output;
  // Within the limits the same file is tracked.
  r = runCommand(trackCmd((dir / "crowd.txt").string() + " -q -c synthetic -o " + (dir / "out.txt").string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(CortTrackCli, BadConfigNamesFileAndLine) {
  const fs::path dir = cort::testing::scratchDir("cli-config");
  makeScene(dir / "scene", 1, 10);
  writeFile(dir / "bad.yaml", "classes: [Car, Pedestrian, Cyclist]\ntrack:\n  in_patiense: 3\n");
  const auto r = runCommand(trackCmd((dir / "scene" / "detections.txt").string() + " -c " + (dir / "bad.yaml").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.yaml:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("track.in_patiense"), std::string::npos) << r.output;
  EXPECT_EQ(runCommand(trackCmd((dir / "scene" / "detections.txt").string() + " -c no-such-preset")).exit_code, 1);
}

TEST(CortTrackCli, OptionsThatDoNotApplyExitTwo) {
  const fs::path dir = cort::testing::scratchDir("cli-options");
  makeScene(dir / "scene", 1, 5);
  const std::string in = (dir / "scene" / "detections.txt").string() + " -c synthetic -o " + (dir / "out").string();
  auto r = runCommand(trackCmd(in + " --set track.in_patiense=3"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--set track.in_patiense=3"), std::string::npos) << r.output;
  r = runCommand(trackCmd(in + " -m monolithic -g Car+Cyclist,Pedestrian"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--groups conflicts with --mode monolithic"), std::string::npos) << r.output;
  EXPECT_EQ(runCommand(trackCmd(in + " -m fastest")).exit_code, 2);
  EXPECT_EQ(runCommand(trackCmd(in + " --output-format csv")).exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing is written before the options are checked";
}

TEST(CortTrackCli, ThreadCountDoesNotChangeTheOutput) {
  const fs::path dir = cort::testing::scratchDir("cli-threads");
  makeScene(dir / "scene", 4, 120);
  const std::string in = (dir / "scene" / "detections.txt").string() + " -e " + (dir / "scene" / "embeddings.csv").string();
  ASSERT_EQ(runCommand(trackCmd(in + " -q -t 1 -o " + (dir / "one.txt").string())).exit_code, 0);
  ASSERT_EQ(runCommand(trackCmd(in + " -q -t 2 -o " + (dir / "two.txt").string())).exit_code, 0);
  const std::string one = readFile(dir / "one.txt");
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, readFile(dir / "two.txt"));
  // The result is a valid KITTI results file naming the scene's classes.
  const auto rows = cort::io::readKittiTracks((dir / "one.txt").string());
  EXPECT_GT(rows.size(), 100u);
}

TEST(CortTrackCli, ComparesModesSideBySideAndWritesJson) {
  const fs::path dir = cort::testing::scratchDir("cli-modes");
  makeScene(dir / "a", 1, 50);
  makeScene(dir / "b", 2, 50);
  fs::create_directories(dir / "folder");
  fs::copy_file(dir / "a" / "detections.txt", dir / "folder" / "a.txt");
  fs::copy_file(dir / "b" / "detections.txt", dir / "folder" / "b.txt");
  const auto r = runCommand(trackCmd((dir / "folder").string() + " -m cort,monolithic,iou-only -r 2 -o " +
                                     (dir / "out").string() + " --json " + (dir / "t.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* mode : {"cort", "monolithic", "iou-only"}) {
    for (const char* seq : {"a", "b"}) EXPECT_TRUE(fs::exists(dir / "out" / mode / (std::string(seq) + ".txt"))) << mode << seq;
  }
  EXPECT_NE(r.output.find("TOTAL"), std::string::npos);
  EXPECT_NE(r.output.find("the time of cort"), std::string::npos);
  const auto json = nlohmann::json::parse(readFile(dir / "t.json"));
  EXPECT_EQ(json["tool"], "cort-track");
  ASSERT_EQ(json["modes"].size(), 3u);
  EXPECT_EQ(json["modes"][1]["mode"], "monolithic");
  EXPECT_GT(json["modes"][0]["us_per_frame"].get<double>(), 0.0);
  EXPECT_EQ(json["sequences"].size(), 6u);
  EXPECT_EQ(json["modes"][0]["frames"].get<int>(), 100);
}

TEST(CortTrackCli, MotSequenceFolderGivesMotResults) {
  const fs::path dir = cort::testing::scratchDir("cli-mot");
  writeFile(dir / "seqs" / "S1" / "seqinfo.ini", "[Sequence]\nname=S1\nframeRate=30\nseqLength=5\nimWidth=640\nimHeight=480\n");
  std::string det;
  for (int f = 1; f <= 4; ++f) {
    det += std::to_string(f) + ",-1," + std::to_string(100 + 2 * f) + ",50,40,90,0.9,-1,-1,-1\n";
    det += std::to_string(f) + ",-1,300,60,40,90,0.8,-1,-1,-1\n";
  }
  writeFile(dir / "seqs" / "S1" / "det" / "det.txt", det);
  fs::create_directories(dir / "seqs" / "NoDet" / "gt");
  writeFile(dir / "seqs" / "NoDet" / "seqinfo.ini", "[Sequence]\nname=NoDet\nseqLength=3\n");
  // The default preset (not the tuned mot one) so that the expected rows follow from the rules.
  const auto r = runCommand(trackCmd((dir / "seqs").string() + " -c default --set classes=[pedestrian] -o " +
                                     (dir / "out").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("skipping"), std::string::npos) << "the folder without det/ is reported";
  const auto rows = cort::io::readMotTracks((dir / "out" / "S1.txt").string());
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().frame, 3);  // confirmed on the third detection (in_patience 2)
  EXPECT_EQ(rows.size(), 4u);        // two objects, frames 3 and 4
}

TEST(CortTrackCli, PrintConfigShowsTheEffectiveConfiguration) {
  const fs::path dir = cort::testing::scratchDir("cli-print");
  makeScene(dir / "scene", 1, 5);
  const auto r = runCommand(trackCmd((dir / "scene" / "detections.txt").string() + " --print-config -t 3 -g Car+Van"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("threads: 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Car"), std::string::npos);
  EXPECT_NE(r.output.find("out_patience"), std::string::npos);
}

TEST(CortTrackCli, EmbeddingsThatDoNotFitAreAnError) {
  const fs::path dir = cort::testing::scratchDir("cli-emb");
  makeScene(dir / "scene", 1, 5);
  writeFile(dir / "bad.csv", "0,99,0.1,0.2\n");
  const auto r = runCommand(trackCmd((dir / "scene" / "detections.txt").string() + " -e " + (dir / "bad.csv").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("bad.csv:1"), std::string::npos) << r.output;
}

TEST(CortTrackCli, TracksTheMot15SequencesThatHaveDetections) {
  const char* data = std::getenv("CORT_SHARED_DATA");
  if (!data || !fs::is_directory(fs::path(data) / "mot15")) {
    GTEST_SKIP() << "MOT15 data not found (CORT_SHARED_DATA=" << (data ? data : "unset") << ")";
  }
  const fs::path out = cort::testing::scratchDir("cli-mot15");
  const auto r = runCommand(trackCmd((fs::path(data) / "mot15").string() + " -q -o " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int files = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_FALSE(cort::io::readMotTracks(e.path().string()).empty()) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 5);
}

}  // namespace
