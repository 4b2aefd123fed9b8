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
// And lazy re-ID against eager on the same clip: cort-tracker (reid.mode lazy) asks cort-reid
// --mode lazy for the detections stage 1 left unmatched only; far fewer embeddings, about the
// same identities.
//
// DDS domains 226, 228, 60 and 61, on the loopback profile; every process is a child stopped by
// its destructor.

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
// Lazy re-ID may lose at most this much IDF1 (a fraction) per class against eager on the clip.
constexpr double kLazyIdf1Margin = 0.03;
// No refresh: on this clip refreshed histories (periods 5 and 10) cost 15 pedestrian IDF1
// points (docs/results.md); refresh period 1 is eager exactly.
constexpr int kLazyRefresh = 0;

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

// cort-detector --publish-images -> cort-reid -> cort-tracker --embeddings -> cort-record on
// DIR/clip, eager or lazy (--set reid.mode=lazy, cort-reid --mode lazy); the stats in DIR.
void runReidPipeline(const fs::path& dir, int domain, bool lazy) {
  ChildProcess record(recordCommand(dir, domain), dir / "record.log");
  const std::string lazy_tracker =
      lazy ? " --set reid.mode=lazy --set reid.refresh_period=" + std::to_string(kLazyRefresh) + " --reid-wait-ms 2000" : "";
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 2000" + lazy_tracker +
                           " --wait-subscribers 1 --wait-timeout 30 --frames " + std::to_string(kFrames) +
                           domainArg(domain) + statsArg(dir / "tracker.json"),
                       dir / "tracker.log");
  // Lazy cort-reid publishes only the answers: it ends on its idle timeout, not a frame count.
  ChildProcess reid(std::string(CORT_REID_BIN) + " -q" +
                        (lazy ? std::string(" --mode lazy --idle-timeout 5") : " --frames " + std::to_string(kFrames)) +
                        domainArg(domain) + statsArg(dir / "reid.json"),
                    dir / "reid.log");
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream clip --publish-images "
                                   "--wait-subscribers 2 --wait-timeout 30 " + (dir / "clip" / "img1").string() +
                                   domainArg(domain) + statsArg(dir / "detector.json"));
  ASSERT_EQ(detector.exit_code, 0) << detector.output;
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  ASSERT_EQ(reid.wait(60s), 0) << reid.log();
  ASSERT_EQ(record.wait(60s), 0) << record.log();
}

double idf1(const nlohmann::json& scores, const char* cls) {
  return scores["classes"][cls]["COMBINED_SEQ"]["Identity"]["IDF1"].get<double>();
}

}  // namespace

// The margin of the last assertion: lazy re-ID without refresh keeps a track's history at its
// birth and stage-2 views, so its stage 2 compares against older views than eager's; measured on
// this clip (docs/results.md): eager and lazy IDF1 within 0.4 points.
TEST(DetectorPipeline, LazyReidComputesFarFewerEmbeddingsThanEagerAndKeepsTheIdentities) {
  const fs::path eager_dir = scratchDir("reid-eager"), lazy_dir = scratchDir("reid-lazy");
  for (const fs::path& dir : {eager_dir, lazy_dir}) {
    const auto synth = renderClip(dir);
    ASSERT_EQ(synth.exit_code, 0) << synth.output;
  }
  {
    ShmCleanup cleanup(60);
    runReidPipeline(eager_dir, 60, false);
  }
  {
    ShmCleanup cleanup(61);
    runReidPipeline(lazy_dir, 61, true);
  }
  const auto eager = readStats(eager_dir / "reid.json"), lazy = readStats(lazy_dir / "reid.json");
  const auto eager_tracked = readStats(eager_dir / "tracker.json"), lazy_tracked = readStats(lazy_dir / "tracker.json");
  // The motion detector is deterministic: both runs see the same detections.
  EXPECT_EQ(count(readStats(eager_dir / "detector.json"), "detections"),
            count(readStats(lazy_dir / "detector.json"), "detections"));
  EXPECT_EQ(count(lazy_tracked, "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(count(readStats(lazy_dir / "record.json"), "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_TRUE(lazy_tracked.value("lazy_reid", false));
  // Every request answered in time with exactly the rows asked for.
  for (const char* bad : {"reid_timeouts", "reid_mismatched", "invalid_embeddings", "invalid_frames"})
    EXPECT_EQ(count(lazy_tracked, bad), 0u) << bad << ": " << lazy_tracked.dump();
  EXPECT_EQ(count(lazy, "requests"), count(lazy_tracked, "reid_requests")) << lazy.dump();
  EXPECT_EQ(count(lazy, "requests_answered"), count(lazy, "requests"));
  EXPECT_EQ(count(lazy, "embeddings"), count(lazy_tracked, "reid_requested"));
  // Far fewer embeddings computed.
  EXPECT_GT(count(lazy, "embeddings"), 0u);
  EXPECT_LT(2 * count(lazy, "embeddings"), count(eager, "embeddings")) << "eager " << eager.dump() << "\nlazy " << lazy.dump();
  const nlohmann::json eager_scores = scoresOf(eager_dir), lazy_scores = scoresOf(lazy_dir);
  std::cout << "embeddings: eager " << count(eager, "embeddings") << ", lazy " << count(lazy, "embeddings") << "\n"
            << "IDF1 car eager " << idf1(eager_scores, "car") << " lazy " << idf1(lazy_scores, "car")
            << ", pedestrian eager " << idf1(eager_scores, "pedestrian") << " lazy " << idf1(lazy_scores, "pedestrian")
            << "\nstep p50/p99 us eager " << eager_tracked.value("step_p50_us", 0.0) << "/" << eager_tracked.value("step_p99_us", 0.0)
            << " lazy " << lazy_tracked.value("step_p50_us", 0.0) << "/" << lazy_tracked.value("step_p99_us", 0.0)
            << ", reid wait p50/p99 us " << lazy_tracked.value("reid_wait_p50_us", 0.0) << "/"
            << lazy_tracked.value("reid_wait_p99_us", 0.0) << "\n";
  for (const char* cls : {"car", "pedestrian"})
    EXPECT_GT(idf1(lazy_scores, cls), idf1(eager_scores, cls) - kLazyIdf1Margin) << cls;
}
