// cort-view --live: drawn as the tracks come over DDS, its video and snapshots equal what the
// offline cort-view draws from the file cort-record wrote of the same tracks, frame for frame.
//   - images from the clip's PNG folder: cort-replay of the clip's detections -> cort-tracker
//     -> cort-record and cort-view --live (domain 70);
//   - images from cort/images: cort-detector --publish-images (raw bgr8) -> cort-tracker ->
//     cort-record and cort-view --live without FRAMES (domain 71);
//   - bad images from this test process are refused, counted, and the good one drawn (domain 73).
// Each process is a child stopped by its destructor; the DDS traffic stays on the loopback profile.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/vision/image_message.hpp"
#include "cortPubSubTypes.h"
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

// An image whose data disagrees with its header, and JPEG bytes that do not decode: each refused
// with a line naming the topic and frame, counted; the good frame after them is drawn, and the
// stream's end_of_stream ends the viewer once that frame's image has come.
TEST(CortViewLive, BadImagesAreCountedAndTheGoodFrameIsDrawn) {
  constexpr int kDomain = 73;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("cort-view-live-bad-images");
  ChildProcess view(std::string(CORT_VIEW_BIN) + " --live -o " + (dir / "v.avi").string() + " --idle-timeout 20" +
                        domainArg(kDomain) + statsArg(dir / "view.json"),
                    dir / "view.log");
  namespace msg = cort::msg;
  cort::dds::Participant participant("cort-view-live-test", kDomain);
  cort::dds::Writer<msg::Image, msg::ImagePubSubType> images(participant, cort::dds::topic::kImages,
                                                             cort::dds::imagesQos(cort::dds::Reliability::Reliable));
  cort::dds::Writer<msg::TrackFrame, msg::TrackFramePubSubType> tracks(participant, cort::dds::topic::kTracks,
                                                                       cort::dds::tracksQos());
  ASSERT_TRUE(images.waitForReaders(1, 30s));
  ASSERT_TRUE(tracks.waitForReaders(1, 30s));
  msg::Image short_data = cort::vision::toImageMessage(cv::Mat(40, 60, CV_8UC3, cv::Scalar(10, 20, 30)), "s", 0,
                                                       cort::vision::ImageEncoding::Bgr8);
  short_data.data().resize(100);
  msg::Image bad_jpeg = cort::vision::toImageMessage(cv::Mat(40, 60, CV_8UC3, cv::Scalar(10, 20, 30)), "s", 1,
                                                     cort::vision::ImageEncoding::Jpeg);
  bad_jpeg.data().assign(64, 0x55);
  const msg::Image good = cort::vision::toImageMessage(cv::Mat(40, 60, CV_8UC3, cv::Scalar(10, 20, 30)), "s", 2,
                                                       cort::vision::ImageEncoding::Bgr8);
  for (const msg::Image* m : std::vector<const msg::Image*>{&short_data, &bad_jpeg, &good}) ASSERT_TRUE(images.write(*m));
  ASSERT_TRUE(images.waitForAcknowledgments(10s));
  msg::TrackFrame frame;  // frame 2 without tracks, then the end of the stream
  frame.stream("s");
  frame.frame(2);
  ASSERT_TRUE(tracks.write(frame));
  frame.frame(3);
  frame.end_of_stream(true);
  ASSERT_TRUE(tracks.write(frame));
  ASSERT_TRUE(tracks.waitForAcknowledgments(10s));
  ASSERT_EQ(view.wait(30s), 0) << view.log();
  const auto stats = readStats(dir / "view.json");
  EXPECT_EQ(count(stats, "invalid_images"), 2u) << stats.dump();
  EXPECT_EQ(count(stats, "images"), 1u);
  EXPECT_EQ(count(stats, "frames"), 1u);
  EXPECT_TRUE(stats.value("ended", false));
  EXPECT_NE(view.log().find("cort/images frame 0: bgr8 data of 100 bytes"), std::string::npos) << view.log();
  EXPECT_NE(view.log().find("cort/images stream 's' frame 1"), std::string::npos) << view.log();
  EXPECT_EQ(framesOf(dir / "v.avi").size(), 1u);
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
