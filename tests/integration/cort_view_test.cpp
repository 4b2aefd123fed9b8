// cort-view on a rendered clip and its ground truth: a video of every frame, the snapshots
// asked for, each track's box drawn in its id's colour; bad files and options are errors.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cort/io/formats.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using cort::testing::runCommand;

namespace {

TEST(CortView, DrawsTheTracksOverEveryFrameAndWritesTheSnapshots) {
  const fs::path dir = cort::testing::scratchDir("cort-view");
  const auto synth = runCommand(std::string(CORT_SYNTH_BIN) +
                                " --preset mix-1-1-4 --frames 20 --width 320 --height 180 --render png --output " +
                                (dir / "clip").string());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  for (const char* tracks : {"gt.txt", "gt/gt.txt"}) {  // KITTI (frames from 0), MOT (from 1)
    SCOPED_TRACE(tracks);
    const fs::path out = dir / (std::string(tracks) == "gt.txt" ? "kitti" : "mot");
    const auto view = runCommand(std::string(CORT_VIEW_BIN) + " " + (dir / "clip" / "img1").string() + " " +
                                 (dir / "clip" / tracks).string() + " -o " + (out / "view.avi").string() +
                                 " --snapshots " + out.string() + " --snapshot-frames 5,9");
    ASSERT_EQ(view.exit_code, 0) << view.output;
    cv::VideoCapture video((out / "view.avi").string(), cv::CAP_OPENCV_MJPEG);
    int frames = 0;
    for (cv::Mat image; video.read(image); ++frames) ASSERT_EQ(image.size(), cv::Size(320, 180));
    EXPECT_EQ(frames, 20);
    EXPECT_TRUE(fs::exists(out / "frame-000005.png"));
    EXPECT_TRUE(fs::exists(out / "frame-000009.png"));
  }
  // The snapshot differs from the rendered frame along the first track's box, nowhere far off.
  const auto gt = cort::io::readKittiTracks((dir / "clip" / "gt.txt").string());
  const cv::Mat drawn = cv::imread((dir / "kitti" / "frame-000005.png").string());
  const cv::Mat plain = cv::imread((dir / "clip" / "img1" / "000006.png").string());  // frame 5, numbered from 1
  ASSERT_FALSE(drawn.empty());
  ASSERT_FALSE(plain.empty());
  cv::Mat diff;
  cv::absdiff(drawn, plain, diff);
  int changed = 0;
  for (const auto& row : gt) {
    if (row.frame != 5) continue;
    const cv::Point corner(static_cast<int>(row.box.x2), static_cast<int>(row.box.y2));
    changed += cv::norm(diff.at<cv::Vec3b>(std::min(corner.y, 179), std::min(corner.x, 319))) > 0;
  }
  EXPECT_GT(changed, 0);
}

TEST(CortView, BadInputIsAnError) {
  const fs::path dir = cort::testing::scratchDir("cort-view-bad");
  const auto none = runCommand(std::string(CORT_VIEW_BIN) + " " + dir.string() + " /nonexistent.txt");
  EXPECT_EQ(none.exit_code, 2) << none.output;  // neither --output nor --snapshots
  const auto missing = runCommand(std::string(CORT_VIEW_BIN) + " " + dir.string() + " /nonexistent.txt -o " +
                                  (dir / "v.avi").string());
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent.txt"), std::string::npos) << missing.output;
}

}  // namespace
