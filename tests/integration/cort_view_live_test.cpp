// cort-view --live: drawn as the tracks come over DDS, its video and snapshots equal what the
// offline cort-view draws from the file cort-record wrote of the same tracks, frame for frame.
//   - images from the clip's PNG folder: cort-replay of the clip's detections -> cort-tracker
//     -> cort-record and cort-view --live (domain 70);
//   - images from cort/images: cort-detector --publish-images (raw bgr8) -> cort-tracker ->
//     cort-record and cort-view --live without FRAMES (domain 71).
// Each process is a child stopped by its destructor; the DDS traffic stays on the loopback profile.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

constexpr int kFrames = 60;
constexpr const char* kSnapshotFrames = "10,30,59";

// DIR/clip: the paper's (2,2,2) mix rendered at 480x180, kFrames frames.
void renderClip(const fs::path& dir) {
  const auto synth = runCommand(std::string(CORT_SYNTH_BIN) + " --preset mix-2-2-2 --frames " + std::to_string(kFrames) +
                                " --width 480 --height 180 --render png --output " + (dir / "clip").string());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
}

std::string liveCommand(const fs::path& dir, const std::string& frames, int domain) {
  return std::string(CORT_VIEW_BIN) + " --live " + frames + " -q -o " + (dir / "live.avi").string() + " --snapshots " +
         (dir / "live").string() + " --snapshot-frames " + kSnapshotFrames + " --idle-timeout 20" + domainArg(domain) +
         statsArg(dir / "view.json");
}

std::string recordCommand(const fs::path& dir, int domain) {
  return std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --expect-frames " +
         std::to_string(kFrames) + domainArg(domain);
}

std::string trackerCommand(int domain) {
  // Two readers of cort/tracks: cort-record and cort-view. Not --frames: the tracker must live
  // to pass the stream's end_of_stream on, which ends cort-view.
  return std::string(CORT_TRACKER_BIN) + " -q -c synthetic --wait-subscribers 2 --wait-timeout 30 --idle-timeout 3" +
         domainArg(domain);
}

// The one file cort-record wrote in DIR/out.
fs::path recordedFile(const fs::path& dir) {
  fs::path file;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "out")) file = entry.path(), ++files;
  EXPECT_EQ(files, 1);
  return file;
}

std::vector<cv::Mat> framesOf(const fs::path& video) {
  cv::VideoCapture capture(video.string(), cv::CAP_OPENCV_MJPEG);
  std::vector<cv::Mat> frames;
  for (cv::Mat image; capture.read(image);) frames.push_back(image.clone());
  return frames;
}

// The offline cort-view over DIR/clip/img1 and the recorded file; then every frame of the two
// videos, and every snapshot, must be equal.
void expectLiveEqualsOffline(const fs::path& dir) {
  const auto offline = runCommand(std::string(CORT_VIEW_BIN) + " " + (dir / "clip" / "img1").string() + " " +
                                  recordedFile(dir).string() + " -o " + (dir / "offline.avi").string() + " --snapshots " +
                                  (dir / "offline").string() + " --snapshot-frames " + kSnapshotFrames);
  ASSERT_EQ(offline.exit_code, 0) << offline.output;
  const std::vector<cv::Mat> live = framesOf(dir / "live.avi"), file = framesOf(dir / "offline.avi");
  ASSERT_EQ(live.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(file.size(), static_cast<std::size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    ASSERT_EQ(live[f].size(), file[f].size()) << "frame " << f;
    EXPECT_EQ(cv::norm(live[f], file[f], cv::NORM_INF), 0.0) << "frame " << f;
  }
  // Tracks were drawn: the snapshots differ from the rendered frames.
  for (const char* f : {"10", "30", "59"}) {
    const std::string name = std::string("frame-0000") + f + ".png";
    const cv::Mat a = cv::imread((dir / "live" / name).string()), b = cv::imread((dir / "offline" / name).string());
    ASSERT_FALSE(a.empty()) << name;
    ASSERT_FALSE(b.empty()) << name;
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << name;
    char plain_name[16];
    std::snprintf(plain_name, sizeof plain_name, "%06d.png", std::stoi(f) + 1);  // img1/ numbers from 1
    const cv::Mat plain = cv::imread((dir / "clip" / "img1" / plain_name).string());
    EXPECT_GT(cv::norm(a, plain, cv::NORM_L1), 0.0) << name << " has no track drawn";
  }
}

TEST(CortViewLive, OverTheClipsFramesDrawsWhatTheOfflineViewerDrawsFromTheRecordedFile) {
  constexpr int kDomain = 70;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("cort-view-live-frames");
  renderClip(dir);
  ChildProcess record(recordCommand(dir, kDomain), dir / "record.log");
  ChildProcess view(liveCommand(dir, (dir / "clip" / "img1").string(), kDomain), dir / "view.log");
  ChildProcess tracker(trackerCommand(kDomain), dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + (dir / "clip" / "detections.txt").string() +
                                 " -c synthetic --stream clip --wait-timeout 30" + domainArg(kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  ASSERT_EQ(record.wait(60s), 0) << record.log();
  ASSERT_EQ(view.wait(60s), 0) << view.log();

  const auto stats = readStats(dir / "view.json");
  EXPECT_EQ(stats.value("stream", ""), "clip");
  EXPECT_EQ(count(stats, "frames"), static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(count(stats, "rows"), static_cast<std::uint64_t>(kFrames));  // six objects, most in view
  EXPECT_TRUE(stats.value("ended", false)) << stats.dump();  // the tracker's end_of_stream
  for (const char* none : {"frames_without_tracks", "dropped_tracks", "invalid_tracks", "unnamed_frames", "out_of_order"})
    EXPECT_EQ(count(stats, none), 0u) << none << ": " << stats.dump();
  expectLiveEqualsOffline(dir);
}

TEST(CortViewLive, OverPublishedImagesDrawsWhatTheOfflineViewerDrawsFromTheRecordedFile) {
  constexpr int kDomain = 71;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("cort-view-live-images");
  renderClip(dir);
  ChildProcess record(recordCommand(dir, kDomain), dir / "record.log");
  ChildProcess view(liveCommand(dir, "", kDomain), dir / "view.log");
  ChildProcess tracker(trackerCommand(kDomain), dir / "tracker.log");
  // Readers: the tracker's of cort/detections; cort-view's of cort/images. Raw images, so that
  // the pixels are the PNGs'.
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c synthetic --stream clip --publish-images "
                                   "--image-encoding bgr8 --wait-subscribers 1 --wait-timeout 30 " +
                                   (dir / "clip" / "img1").string() + domainArg(kDomain));
  ASSERT_EQ(detector.exit_code, 0) << detector.output;
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  ASSERT_EQ(record.wait(60s), 0) << record.log();
  ASSERT_EQ(view.wait(60s), 0) << view.log();

  const auto stats = readStats(dir / "view.json");
  EXPECT_EQ(count(stats, "frames"), static_cast<std::uint64_t>(kFrames)) << stats.dump();
  EXPECT_EQ(count(stats, "images"), static_cast<std::uint64_t>(kFrames));
  EXPECT_TRUE(stats.value("ended", false)) << stats.dump();
  for (const char* none : {"dropped_images", "dropped_tracks", "invalid_images", "invalid_tracks", "unnamed_frames"})
    EXPECT_EQ(count(stats, none), 0u) << none << ": " << stats.dump();
  expectLiveEqualsOffline(dir);
}

TEST(CortViewLive, ATracksFileWithLiveIsAUsageError) {
  const fs::path dir = scratchDir("cort-view-live-bad");
  const auto both = runCommand(std::string(CORT_VIEW_BIN) + " --live " + dir.string() + " /nonexistent.txt -o " +
                               (dir / "v.avi").string());
  EXPECT_EQ(both.exit_code, 2) << both.output;
  EXPECT_NE(both.output.find("--live"), std::string::npos) << both.output;
  const auto missing = runCommand(std::string(CORT_VIEW_BIN) + " --live /nonexistent-folder -o " + (dir / "v.avi").string() +
                                  " --domain 72");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent-folder"), std::string::npos) << missing.output;
}

}  // namespace
