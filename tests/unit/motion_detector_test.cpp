// cort-detector's motion backend and frame source, on frames cort_synth_render draws: a moving
// object is found where the truth says, with its class from its shape, once the background is
// learnt; bad options, sizes and sources are clear errors naming what is wrong.

#include <filesystem>
#include <functional>
#include <tuple>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cort/detector/frame_source.hpp"
#include "cort/detector/motion_detector.hpp"
#include "cort/geometry/box_similarity.hpp"
#include "cort/synth/scene_renderer.hpp"
#include "integration/run_command.hpp"
#include "unit/detector_test_support.hpp"

namespace cort::detector {
namespace {

using test_support::classes;
using test_support::errorOf;

io::TrackedBox object(const char* type, double x, double y, double w, double h) {
  io::TrackedBox r;
  r.id = 1;
  r.type = type;
  r.box = Box{x, y, x + w, y + h};
  return r;
}

// 20 frames of background, then 30 of one object that appears and moves 6 px a frame; the
// detections of the last frame, and the object's true box.
struct MovingRun {
  std::vector<Detection> last;
  Box truth;
};
MovingRun moving(const char* type, double w, double h) {
  const synth::SceneRenderer renderer(640, 360, classes(), {5, 2.0});
  MotionDetector detector({}, classes());
  MovingRun run;
  for (int f = 0; f < 20; ++f) (void)detector.detect(renderer.render(f, {}).image);
  for (int f = 20; f < 50; ++f) {
    const io::TrackedBox o = object(type, 60 + 6.0 * (f - 20), 300 - h, w, h);
    run.last = detector.detect(renderer.render(f, {o}).image);
    run.truth = o.box;
  }
  return run;
}

TEST(MotionDetector, AMovingObjectIsFoundWhereItIsWithTheClassOfItsShape) {
  for (const auto& [type, w, h] : {std::tuple{"Car", 160.0, 90.0}, std::tuple{"Pedestrian", 40.0, 110.0},
                                   std::tuple{"Cyclist", 70.0, 100.0}}) {
    SCOPED_TRACE(type);
    const MovingRun run = moving(type, w, h);
    ASSERT_EQ(run.last.size(), 1u);
    EXPECT_EQ(classes().name(run.last[0].class_id), type);
    EXPECT_GT(iou(run.last[0].box, run.truth), 0.7) << run.last[0].box.x1 << " " << run.last[0].box.y1 << " "
                                                    << run.last[0].box.x2 << " " << run.last[0].box.y2;
    EXPECT_GE(run.last[0].score, 0.5f);
    EXPECT_LE(run.last[0].score, 1.0f);
  }
}

TEST(MotionDetector, AStaticSceneHasNoDetections) {
  const synth::SceneRenderer renderer(640, 360, classes(), {5, 2.0});
  MotionDetector detector({}, classes());
  std::size_t found = 0;
  for (int f = 0; f < 30; ++f) found += detector.detect(renderer.render(f, {}).image).size();
  EXPECT_EQ(found, 0u);
}

TEST(MotionDetector, BadOptionsAndImagesAreErrors) {
  MotionDetectorOptions unknown;
  unknown.rules = {{"Bus", 0, 1}};
  EXPECT_EQ(errorOf([&] { MotionDetector(unknown, classes()); }),
            "motion.rules: class 'Bus' is not one of the configuration's classes");
  MotionDetectorOptions even;
  even.close_size = 8;
  EXPECT_EQ(errorOf([&] { MotionDetector(even, classes()); }), "motion.close_size must be an odd number in [1, 99], not 8");
  MotionDetectorOptions none;
  none.rules.clear();
  EXPECT_THROW(MotionDetector(none, classes()), std::invalid_argument);
  MotionDetector detector({}, classes());
  (void)detector.detect(cv::Mat(100, 200, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_EQ(errorOf([&] { detector.detect(cv::Mat(100, 201, CV_8UC3, cv::Scalar(1, 2, 3))); }),
            "motion detector: image of 201x100 after 200x100 ones: a stream's images keep one size");
  EXPECT_THROW(detector.detect(cv::Mat(100, 200, CV_32FC3)), std::invalid_argument);
  EXPECT_THROW(detector.detect(cv::Mat()), std::invalid_argument);
}

TEST(FrameSource, AFolderReadsInNameOrderAndAVideoFrameByFrame) {
  const auto dir = testing::scratchDir("frame-source");
  std::filesystem::create_directories(dir / "seq" / "img1");
  std::ofstream(dir / "seq" / "seqinfo.ini") << "[Sequence]\nname=seq\nframeRate=25\nseqLength=3\n";
  cv::VideoWriter video((dir / "clip.avi").string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                        12, cv::Size(64, 48));
  ASSERT_TRUE(video.isOpened());
  for (int i = 0; i < 3; ++i) {
    const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(40 * i, 10, 200));
    ASSERT_TRUE(cv::imwrite((dir / "seq" / "img1" / ("00000" + std::to_string(3 - i) + ".png")).string(), image));
    video.write(image);
  }
  video.release();
  std::ofstream(dir / "seq" / "img1" / "notes.txt") << "not an image";

  FrameSource folder((dir / "seq" / "img1").string());
  EXPECT_EQ(folder.name(), "seq");
  EXPECT_DOUBLE_EQ(folder.frameRate(), 25.0);
  EXPECT_EQ(folder.frameCount(), 3);
  cv::Mat image;
  std::int64_t number = -1;
  std::vector<int> blues;
  while (folder.read(image, number)) {
    EXPECT_EQ(number, static_cast<std::int64_t>(blues.size()));
    blues.push_back(image.at<cv::Vec3b>(0, 0)[0]);
  }
  EXPECT_EQ(blues, (std::vector<int>{80, 40, 0}));  // 000001.png was written last

  FrameSource clip((dir / "clip.avi").string());
  EXPECT_EQ(clip.name(), "clip");
  EXPECT_DOUBLE_EQ(clip.frameRate(), 12.0);
  int frames = 0;
  while (clip.read(image, number)) ++frames;
  EXPECT_EQ(frames, 3);
}

TEST(FrameSource, BadSourcesAndImagesAreErrorsNamingTheFile) {
  const auto dir = testing::scratchDir("frame-source-bad");
  EXPECT_EQ(errorOf([&] { FrameSource((dir / "missing").string()); }), (dir / "missing").string() + ": no such file or folder");
  EXPECT_EQ(errorOf([&] { FrameSource(dir.string()); }), dir.string() + ": no .png, .jpg, .jpeg or .bmp images in the folder");
  std::ofstream(dir / "junk.avi") << "not a video";
  EXPECT_EQ(errorOf([&] { FrameSource((dir / "junk.avi").string()); }), (dir / "junk.avi").string() + ": not a video OpenCV can read");
  EXPECT_NE(errorOf([&] { FrameSource("camera:x"); }).find("a camera is camera:N"), std::string::npos);
  // A camera that does not exist (no /dev/video999 here).
  EXPECT_EQ(errorOf([&] { FrameSource("camera:999"); }), "camera:999: cannot open the camera /dev/video999");

  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), cv::Mat(10, 20, CV_8UC3, cv::Scalar(0, 0, 0))));
  ASSERT_TRUE(cv::imwrite((dir / "b.png").string(), cv::Mat(10, 21, CV_8UC3, cv::Scalar(0, 0, 0))));
  std::ofstream(dir / "c.png") << "truncated";
  FrameSource folder(dir.string());
  cv::Mat image;
  std::int64_t number = 0;
  ASSERT_TRUE(folder.read(image, number));
  EXPECT_EQ(errorOf([&] { folder.read(image, number); }),
            (dir / "b.png").string() + ": frame 1 is 21x10, the stream's first was 20x10");
  std::filesystem::remove(dir / "b.png");
  FrameSource truncated(dir.string());
  ASSERT_TRUE(truncated.read(image, number));
  EXPECT_EQ(errorOf([&] { truncated.read(image, number); }), (dir / "c.png").string() + ": not an image OpenCV can decode");
}

// A source that vanishes while it is read: the folder's images removed after it was listed (a
// camera's frames gone), and a video file cut short.
TEST(FrameSource, ImagesThatVanishAreErrorsAndACutVideoEndsWhereItIsCut) {
  const auto dir = testing::scratchDir("frame-source-vanish");
  for (int i = 1; i <= 3; ++i)
    ASSERT_TRUE(cv::imwrite((dir / ("00000" + std::to_string(i) + ".png")).string(), cv::Mat(10, 20, CV_8UC3, cv::Scalar(i))));
  FrameSource folder(dir.string());
  cv::Mat image;
  std::int64_t number = -1;
  ASSERT_TRUE(folder.read(image, number));
  std::filesystem::remove(dir / "000002.png");
  EXPECT_EQ(errorOf([&] { folder.read(image, number); }),
            (dir / "000002.png").string() + ": frame 1 is gone (removed after the folder was listed)");

  // 20 frames of Motion-JPEG, then the file cut at half its size: the frames before the cut
  // read, then the video ends (OpenCV's reader stops at the first frame it cannot read).
  const auto video_path = dir / "clip.avi";
  cv::VideoWriter video(video_path.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                        cv::Size(64, 48));
  ASSERT_TRUE(video.isOpened());
  cv::Mat noise(48, 64, CV_8UC3);
  for (int i = 0; i < 20; ++i) {
    cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
    video.write(noise);
  }
  video.release();
  std::filesystem::resize_file(video_path, std::filesystem::file_size(video_path) / 2);
  int frames = 0;
  try {
    FrameSource cut(video_path.string());
    while (cut.read(image, number)) ++frames;
    EXPECT_LT(frames, 20);
  } catch (const std::runtime_error& error) {
    // Or OpenCV does not open it at all: an error naming the file.
    EXPECT_NE(std::string(error.what()).find(video_path.string()), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace cort::detector
