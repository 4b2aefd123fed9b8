// The camera pipeline on pixels: cort-synth renders a clip (the paper's 2,2,2 class mix, objects
// occluding each other), cort-detector finds the objects in its frames with the motion backend
// and publishes them, cort-tracker tracks them, cort-record writes the tracks, and cort-eval
// scores them against the clip's ground truth. Every frame must come through, and the scores
// must be those of a working pipeline (the figures measured when this was written: HOTA 40.8
// car, 48.2 pedestrian; a broken detector or a mismatched class table scores near 0).
//
// And the same with cort-reid between them: cort-detector --publish-images, cort-reid embeds
// every detection from its image (hsv-stripes), cort-tracker --embeddings runs stage 2 on them.
//
// DDS domains 226 and 228, on the loopback profile; every process is a child stopped by its
// destructor.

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

constexpr int kFrames = 200;

// The KITTI scores of DIR/out against DIR/clip/gt.txt (cort-eval --json).
nlohmann::json scoresOf(const fs::path& dir) {
  fs::create_directories(dir / "gt");
  fs::copy_file(dir / "clip" / "gt.txt", dir / "gt" / "clip.txt", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "gt" / "evaluate_tracking.seqmap.training") << "clip empty 0 " << kFrames << "\n";
  const auto eval = runCommand(std::string(CORT_EVAL_BIN) + " --benchmark kitti --gt " + (dir / "gt").string() +
                               " --tracker " + (dir / "out").string() + " --json " + (dir / "eval.json").string());
  EXPECT_EQ(eval.exit_code, 0) << eval.output;
  std::cout << eval.output;
  return nlohmann::json::parse(readFile(dir / "eval.json"));
}

// DIR/clip: the paper's (2,2,2) mix rendered, kFrames frames at 960x360, the rendered objects
// occluding each other (no synthetic occlusion or false positives).
CommandResult renderClip(const fs::path& dir) {
  return runCommand(std::string(CORT_SYNTH_BIN) + " --preset mix-2-2-2 --frames " + std::to_string(kFrames) +
                    " --width 960 --height 360 --render png --occlusion-rate 0 --fp-rate 0 --output " +
                    (dir / "clip").string());
}

// cort-record of every frame into DIR/out.
std::string recordCommand(const fs::path& dir, int domain) {
  return std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --expect-frames " +
         std::to_string(kFrames) + domainArg(domain) + statsArg(dir / "record.json");
}

double hota(const nlohmann::json& scores, const char* cls) {
  return scores["classes"][cls]["COMBINED_SEQ"]["HOTA"]["HOTA"].get<double>();
}

TEST(DetectorPipeline, RenderedClipThroughDetectorTrackerAndRecorderScoresAsAWorkingPipeline) {
  constexpr int kDomain = 226;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("detector-pipeline");
  const auto synth = renderClip(dir);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;

  ChildProcess record(recordCommand(dir, kDomain), dir / "record.log");
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --wait-subscribers 1 --wait-timeout 30 --frames " +
                           std::to_string(kFrames) + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                       dir / "tracker.log");
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream clip --wait-timeout 30 " +
                                   (dir / "clip" / "img1").string() + domainArg(kDomain) + statsArg(dir / "detector.json"));
  ASSERT_EQ(detector.exit_code, 0) << detector.output;
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  ASSERT_EQ(record.wait(60s), 0) << record.log();

  const auto detected = readStats(dir / "detector.json");
  EXPECT_EQ(count(detected, "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(count(detected, "detections"), static_cast<std::uint64_t>(kFrames));  // six objects, most in view
  EXPECT_TRUE(detected.value("ended", false));
  EXPECT_EQ(count(readStats(dir / "tracker.json"), "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(count(readStats(dir / "tracker.json"), "invalid_frames"), 0u);
  EXPECT_EQ(count(readStats(dir / "record.json"), "frames"), static_cast<std::uint64_t>(kFrames));

  // cort-eval, KITTI benchmark: the rendered gt.txt is KITTI label_02 with the rendered occlusion.
  const nlohmann::json scores = scoresOf(dir);
  EXPECT_GT(hota(scores, "car"), 0.3);
  EXPECT_GT(hota(scores, "pedestrian"), 0.3);
}

TEST(DetectorPipeline, WithReidEveryDetectionGetsItsEmbeddingAndStageTwoRuns) {
  constexpr int kDomain = 228;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("reid-pipeline");
  const auto synth = renderClip(dir);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  ChildProcess record(recordCommand(dir, kDomain), dir / "record.log");
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 2000 "
                           "--wait-subscribers 1 --wait-timeout 30 --frames " + std::to_string(kFrames) +
                           domainArg(kDomain) + statsArg(dir / "tracker.json"),
                       dir / "tracker.log");
  ChildProcess reid(std::string(CORT_REID_BIN) + " -q --frames " + std::to_string(kFrames) + domainArg(kDomain) +
                        statsArg(dir / "reid.json"),
                    dir / "reid.log");
  // Two readers of cort/detections (the tracker and cort-reid) and cort-reid's of cort/images.
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream clip --publish-images "
                                   "--wait-subscribers 2 --wait-timeout 30 " + (dir / "clip" / "img1").string() +
                                   domainArg(kDomain) + statsArg(dir / "detector.json"));
  ASSERT_EQ(detector.exit_code, 0) << detector.output;
  ASSERT_EQ(reid.wait(60s), 0) << reid.log();
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  ASSERT_EQ(record.wait(60s), 0) << record.log();

  const auto detected = readStats(dir / "detector.json");
  const auto embedded = readStats(dir / "reid.json");
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(detected, "images"), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(count(embedded, "frames"), static_cast<std::uint64_t>(kFrames)) << embedded.dump();
  EXPECT_EQ(count(embedded, "embeddings"), count(detected, "detections"));
  EXPECT_EQ(count(embedded, "unjoined"), 0u);
  EXPECT_EQ(count(embedded, "invalid_images"), 0u);
  EXPECT_EQ(count(tracked, "frames"), static_cast<std::uint64_t>(kFrames));
  for (const char* bad : {"invalid_embeddings", "stale_embeddings", "mismatched_embeddings", "invalid_frames"})
    EXPECT_EQ(count(tracked, bad), 0u) << bad << ": " << tracked.dump();
  EXPECT_EQ(count(readStats(dir / "record.json"), "frames"), static_cast<std::uint64_t>(kFrames));
  const nlohmann::json scores = scoresOf(dir);
  EXPECT_GT(hota(scores, "car"), 0.3);
  EXPECT_GT(hota(scores, "pedestrian"), 0.3);
}

}  // namespace
