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
// One clip, with occlusions and objects that leave and come back, goes through both; with re-ID
// there must be fewer ID switches and a higher IDF1 (the figures are in docs/results.md, "The
// camera pipeline on pixels"). And lazy re-ID against eager on a clip: cort-tracker (reid.mode
// lazy) asks cort-reid --mode lazy for the detections stage 1 left unmatched only; far fewer
// embeddings, about the same identities.
//
// DDS domains 226, 228, 60 and 61, on the loopback profile; every process is a child stopped by
// its destructor.

#include <algorithm>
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
// Lazy re-ID may lose at most this much IDF1 (a fraction, pooled over car and pedestrian)
// against eager on the clip.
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
// occluding each other (no synthetic occlusion or false positives), and objects that leave
// coming back, the same id and look, after 10..25 frames (within the tracks' out_patience of 30).
CommandResult renderClip(const fs::path& dir) {
  return runCommand(std::string(CORT_SYNTH_BIN) + " --preset mix-2-2-2 --frames " + std::to_string(kFrames) +
                    " --width 960 --height 360 --render png --occlusion-rate 0 --fp-rate 0 --reentry-rate 1 "
                    "--reentry-absence 10,25 --output " + (dir / "clip").string());
}

// cort-record of every frame into DIR/out.
std::string recordCommand(const fs::path& dir, int domain) {
  return std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --expect-frames " +
         std::to_string(kFrames) + domainArg(domain) + statsArg(dir / "record.json");
}

double hota(const nlohmann::json& scores, const char* cls) {
  return scores["classes"][cls]["COMBINED_SEQ"]["HOTA"]["HOTA"].get<double>();
}

// Identity figures over the evaluated classes (car and pedestrian): IDF1 of the pooled
// identity counts, and the ID switches summed.
struct Identities {
  double idf1 = 0;
  long idsw = 0, ids = 0;
};
Identities identitiesOf(const nlohmann::json& scores) {
  double idtp = 0, idfp = 0, idfn = 0;
  Identities out;
  for (const char* cls : {"car", "pedestrian"}) {
    const nlohmann::json& c = scores["classes"][cls]["COMBINED_SEQ"];
    idtp += c["Identity"]["IDTP"].get<double>();
    idfp += c["Identity"]["IDFP"].get<double>();
    idfn += c["Identity"]["IDFN"].get<double>();
    out.idsw += c["CLEAR"]["IDSW"].get<long>();
    out.ids += c["Count"]["IDs"].get<long>();
  }
  out.idf1 = idtp / std::max(1.0, idtp + 0.5 * idfp + 0.5 * idfn);
  return out;
}

// The IoU-only pipeline on DIR/clip: cort-detector -> cort-tracker -> cort-record, scored.
nlohmann::json runIouOnly(const fs::path& dir, int domain) {
  ShmCleanup cleanup(domain);
  ChildProcess record(recordCommand(dir, domain), dir / "record.log");
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --wait-subscribers 1 --wait-timeout 30 --frames " +
                           std::to_string(kFrames) + domainArg(domain) + statsArg(dir / "tracker.json"),
                       dir / "tracker.log");
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream clip --wait-timeout 30 " +
                                   (dir / "clip" / "img1").string() + domainArg(domain) + statsArg(dir / "detector.json"));
  EXPECT_EQ(detector.exit_code, 0) << detector.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();

  const auto detected = readStats(dir / "detector.json");
  EXPECT_EQ(count(detected, "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(count(detected, "detections"), static_cast<std::uint64_t>(kFrames));  // six objects, most in view
  EXPECT_TRUE(detected.value("ended", false));
  EXPECT_EQ(count(readStats(dir / "tracker.json"), "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(count(readStats(dir / "tracker.json"), "invalid_frames"), 0u);
  EXPECT_EQ(count(readStats(dir / "record.json"), "frames"), static_cast<std::uint64_t>(kFrames));
  // cort-eval, KITTI benchmark: the rendered gt.txt is KITTI label_02 with the rendered occlusion.
  return scoresOf(dir);
}

// cort-detector --publish-images -> cort-reid -> cort-tracker --embeddings -> cort-record on
// DIR/clip, eager or lazy (--set reid.mode=lazy, cort-reid --mode lazy); the stats in DIR.
void runReidPipeline(const fs::path& dir, int domain, bool lazy) {
  ShmCleanup cleanup(domain);
  ChildProcess record(recordCommand(dir, domain), dir / "record.log");
  const std::string lazy_tracker =
      lazy ? " --set reid.mode=lazy --set reid.refresh_period=" + std::to_string(kLazyRefresh) + " --reid-wait-ms 2000" : "";
  ChildProcess tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 10000" + lazy_tracker +
                           " --wait-subscribers 1 --wait-timeout 30 --frames " + std::to_string(kFrames) +
                           domainArg(domain) + statsArg(dir / "tracker.json"),
                       dir / "tracker.log");
  // Lazy cort-reid publishes only the answers: it ends on its idle timeout, not a frame count.
  ChildProcess reid(std::string(CORT_REID_BIN) + " -q" +
                        (lazy ? std::string(" --mode lazy --idle-timeout 5") : " --frames " + std::to_string(kFrames)) +
                        domainArg(domain) + statsArg(dir / "reid.json"),
                    dir / "reid.log");
  // Two readers of cort/detections (the tracker and cort-reid) and cort-reid's of cort/images.
  // At a camera's pace (20 frames/s): unpaced on a loaded machine, the detector ran ahead of
  // cort-reid and the tracker, whose join of detections and embeddings is bounded, tracked 136
  // frames IoU-only (iou_only_overflow); the long --join-wait-ms likewise keeps a stalled
  // cort-reid from making frames late (56 with 2000 ms, once).
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream clip --publish-images "
                                   "--rate 20 --wait-subscribers 2 --wait-timeout 30 " + (dir / "clip" / "img1").string() +
                                   domainArg(domain) + statsArg(dir / "detector.json"));
  EXPECT_EQ(detector.exit_code, 0) << detector.output;
  EXPECT_EQ(reid.wait(60s), 0) << reid.log();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
}

// The eager pipeline, run, checked and scored.
nlohmann::json runWithReid(const fs::path& dir, int domain) {
  runReidPipeline(dir, domain, /*lazy=*/false);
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
  // Frames tracked without their embeddings (they came too late, the join overflowed, or the
  // re-ID skipped them): timing, so not asserted, but printed: many of them would explain a
  // failing comparison below.
  std::cout << "frames tracked IoU-only: late " << count(tracked, "iou_only_late") << ", overflow "
            << count(tracked, "iou_only_overflow") << ", skipped by the re-ID " << count(tracked, "iou_only_skipped")
            << ", at the run's end " << count(tracked, "iou_only_run_end") << "\n";
  EXPECT_EQ(count(readStats(dir / "record.json"), "frames"), static_cast<std::uint64_t>(kFrames));
  return scoresOf(dir);
}

// One clip, rendered once, through both pipelines: each scores as a working pipeline, and re-ID
// keeps identities across the occlusions and re-entries that IoU alone loses.
TEST(DetectorPipeline, WithReidFewerIdSwitchesAndAHigherIdf1ThanIouOnlyOnAClipWithOcclusionsAndReentries) {
  const fs::path iou_dir = scratchDir("detector-pipeline");
  const auto synth = renderClip(iou_dir);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const fs::path reid_dir = scratchDir("reid-pipeline");
  fs::create_directory_symlink(iou_dir / "clip", reid_dir / "clip");

  const nlohmann::json iou = runIouOnly(iou_dir, 226);
  const nlohmann::json reid = runWithReid(reid_dir, 228);
  for (const nlohmann::json* scores : {&iou, &reid}) {
    EXPECT_GT(hota(*scores, "car"), 0.3);
    EXPECT_GT(hota(*scores, "pedestrian"), 0.3);
  }
  const Identities a = identitiesOf(iou), b = identitiesOf(reid);
  std::cout << "IoU only: IDF1 " << 100 * a.idf1 << " IDSW " << a.idsw << " ids " << a.ids << "; with cort-reid: IDF1 "
            << 100 * b.idf1 << " IDSW " << b.idsw << " ids " << b.ids << "\n";
  EXPECT_LT(b.idsw, a.idsw);
  EXPECT_GT(b.idf1, a.idf1);
}

double idf1(const nlohmann::json& scores, const char* cls) {
  return scores["classes"][cls]["COMBINED_SEQ"]["Identity"]["IDF1"].get<double>();
}

}  // namespace

// The margin of the last assertion: lazy re-ID without refresh keeps a track's history at its
// birth and stage-2 views, so its stage 2 compares against older views than eager's; measured on
// the re-entry clip (docs/results.md): pooled IDF1 eager 59.5, lazy 57.5.
TEST(DetectorPipeline, LazyReidComputesFarFewerEmbeddingsThanEagerAndKeepsTheIdentities) {
  const fs::path eager_dir = scratchDir("reid-eager"), lazy_dir = scratchDir("reid-lazy");
  const auto synth = renderClip(eager_dir);
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  fs::create_directory_symlink(eager_dir / "clip", lazy_dir / "clip");
  runReidPipeline(eager_dir, 60, /*lazy=*/false);
  runReidPipeline(lazy_dir, 61, /*lazy=*/true);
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
  // Pooled over both classes: per class, lazy moved identity errors between the classes (on the
  // re-entry clip: car IDF1 +8.8, pedestrian -8.6 points), the total barely.
  const Identities e = identitiesOf(eager_scores), l = identitiesOf(lazy_scores);
  std::cout << "IDF1 pooled eager " << 100 * e.idf1 << " lazy " << 100 * l.idf1 << "; IDSW eager " << e.idsw << " lazy "
            << l.idsw << "\n";
  EXPECT_GT(l.idf1, e.idf1 - kLazyIdf1Margin);
}
