// cort::synth::SceneRenderer: the synthetic scene drawn as frames. Known properties: the same
// seed gives the same pixels; an object changes pixels only inside its box; the nearer of two
// overlapping objects (lower box bottom) is drawn over the farther, and the visible fractions say
// so; identities look different. And cort-synth --render: a MOTChallenge sequence (PNG frames,
// gt/gt.txt, seqinfo.ini) and a Motion-JPEG video that OpenCV reads back, frame for frame.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cort/io/formats.hpp"
#include "cort/synth/scene_renderer.hpp"
#include "integration/run_command.hpp"

namespace cort::synth {
namespace {

const ClassNames& classes() {
  static const ClassNames names({"Car", "Pedestrian", "Cyclist"});
  return names;
}

io::TrackedBox row(std::int64_t id, const char* type, double x1, double y1, double x2, double y2) {
  io::TrackedBox r;
  r.id = id;
  r.type = type;
  r.box = {x1, y1, x2, y2};
  return r;
}

// Pixels where two images differ.
cv::Mat differs(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff, any;
  cv::absdiff(a, b, diff);
  cv::cvtColor(diff, any, cv::COLOR_BGR2GRAY);
  return any > 0;
}

const RenderOptions kNoiseless{7, 0.0};

TEST(SceneRenderer, TheSameSeedGivesTheSamePixelsAndAnotherSeedOthers) {
  const std::vector<io::TrackedBox> rows = {row(1, "Car", 100, 150, 260, 250), row(2, "Pedestrian", 400, 120, 440, 230)};
  const RenderedFrame a = SceneRenderer(640, 360, classes(), {3, 2.0}).render(5, rows);
  const RenderedFrame b = SceneRenderer(640, 360, classes(), {3, 2.0}).render(5, rows);
  const RenderedFrame c = SceneRenderer(640, 360, classes(), {4, 2.0}).render(5, rows);
  ASSERT_EQ(a.image.size(), cv::Size(640, 360));
  ASSERT_EQ(a.image.type(), CV_8UC3);
  EXPECT_EQ(cv::countNonZero(differs(a.image, b.image)), 0);
  EXPECT_GT(cv::countNonZero(differs(a.image, c.image)), 1000);
  EXPECT_EQ(a.visible, b.visible);
  // The sensor noise changes with the frame, the scene does not.
  const RenderedFrame next = SceneRenderer(640, 360, classes(), {3, 2.0}).render(6, rows);
  EXPECT_GT(cv::countNonZero(differs(a.image, next.image)), 1000);
}

TEST(SceneRenderer, AnObjectChangesPixelsOnlyInsideItsBoxAndIsWhollyVisibleAlone) {
  const SceneRenderer renderer(640, 360, classes(), kNoiseless);
  const RenderedFrame empty = renderer.render(0, {});
  for (const char* type : {"Car", "Pedestrian", "Cyclist", "Unknown"}) {
    SCOPED_TRACE(type);
    const RenderedFrame one = renderer.render(0, {row(1, type, 200.2, 150.5, 300.7, 280.1)});
    ASSERT_EQ(one.visible.size(), 1u);
    EXPECT_DOUBLE_EQ(one.visible[0], 1.0);
    const cv::Mat changed = differs(empty.image, one.image);
    const cv::Rect box(200, 150, 101, 131);  // floor x1, y1 to ceil x2, y2
    EXPECT_GT(cv::countNonZero(changed(box)), 101 * 131 / 5);  // the outline fills a good part
    EXPECT_EQ(cv::countNonZero(changed), cv::countNonZero(changed(box)));
  }
}

TEST(SceneRenderer, TheNearerObjectIsDrawnOverTheFartherAndTheFractionsSaySo) {
  const SceneRenderer renderer(640, 360, classes(), kNoiseless);
  const io::TrackedBox far = row(1, "Car", 100, 100, 300, 220);   // bottom 220
  const io::TrackedBox near = row(2, "Car", 200, 150, 400, 260);  // bottom 260: nearer
  const RenderedFrame both = renderer.render(0, {far, near});
  const RenderedFrame near_alone = renderer.render(0, {near});
  const RenderedFrame far_alone = renderer.render(0, {far});
  ASSERT_EQ(both.visible.size(), 2u);
  EXPECT_DOUBLE_EQ(both.visible[1], 1.0);
  EXPECT_GT(both.visible[0], 0.3);
  EXPECT_LT(both.visible[0], 0.9);
  // Wherever the near car is drawn, the picture is the near car's, whatever the far one drew.
  const cv::Mat near_outline = differs(renderer.render(0, {}).image, near_alone.image);
  EXPECT_GT(cv::countNonZero(near_outline), 10000);
  EXPECT_EQ(cv::countNonZero(differs(both.image, near_alone.image) & near_outline), 0);
  EXPECT_GT(cv::countNonZero(differs(both.image, far_alone.image) & near_outline), 1000);
  // The order of the rows does not matter, only depth.
  const RenderedFrame swapped = renderer.render(0, {near, far});
  EXPECT_EQ(cv::countNonZero(differs(both.image, swapped.image)), 0);
  EXPECT_DOUBLE_EQ(swapped.visible[0], 1.0);
  EXPECT_DOUBLE_EQ(swapped.visible[1], both.visible[0]);
}

TEST(SceneRenderer, IdentitiesLookDifferent) {
  const SceneRenderer renderer(640, 360, classes(), kNoiseless);
  const cv::Rect box(200, 100, 120, 160);
  std::vector<cv::Scalar> means;
  for (std::int64_t id = 1; id <= 6; ++id)
    means.push_back(cv::mean(renderer.render(0, {row(id, "Pedestrian", 200, 100, 320, 260)}).image(box)));
  for (std::size_t i = 0; i < means.size(); ++i)
    for (std::size_t j = i + 1; j < means.size(); ++j) EXPECT_GT(cv::norm(means[i] - means[j]), 3.0) << i << " " << j;
}

TEST(SceneRenderer, BadSizesAndBoxesAreErrors) {
  EXPECT_THROW(SceneRenderer(8, 360, classes()), std::invalid_argument);
  EXPECT_THROW(SceneRenderer(640, 100000, classes()), std::invalid_argument);
  EXPECT_THROW(SceneRenderer(640, 360, classes(), {1, -1.0}), std::invalid_argument);
  const SceneRenderer renderer(640, 360, classes());
  EXPECT_THROW(renderer.render(0, {row(1, "Car", 0, 0, std::nan(""), 10)}), std::invalid_argument);
  // Boxes outside the image or thinner than two pixels draw nothing and are not visible.
  const RenderedFrame outside = renderer.render(0, {row(1, "Car", -500, -500, -100, -100), row(2, "Car", 10, 10, 11, 90)});
  EXPECT_EQ(outside.visible, (std::vector<double>{0.0, 0.0}));
}

TEST(SceneRenderer, RenderedVisibilityGivesKittiOcclusionLevels) {
  std::vector<io::TrackedBox> rows(4);
  rows[0].visibility = 1.0;
  rows[1].visibility = 0.5;  // half outside the image
  rows[2].visibility = 1.0;
  rows[3].visibility = 1.0;
  applyRenderedVisibility(rows, {1.0, 0.96, 0.6, 0.1});
  EXPECT_DOUBLE_EQ(rows[0].visibility, 1.0);
  EXPECT_DOUBLE_EQ(rows[1].visibility, 0.48);
  EXPECT_DOUBLE_EQ(rows[3].visibility, 0.1);
  EXPECT_EQ(rows[0].occluded, 0);
  EXPECT_EQ(rows[1].occluded, 0);
  EXPECT_EQ(rows[2].occluded, 1);
  EXPECT_EQ(rows[3].occluded, 2);
  EXPECT_THROW(applyRenderedVisibility(rows, {1.0}), std::invalid_argument);
}

std::string fileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CortSynthRender, WritesAMotSequenceAndAVideoThatReadBack) {
  const auto dir = testing::scratchDir("cort-synth-render");
  constexpr int kFrames = 30;
  const std::string command = std::string(CORT_SYNTH_BIN) + " --preset mix-2-2-2 --frames " +
                              std::to_string(kFrames) + " --width 640 --height 360 --render both --fps 15 --output ";
  const auto first = testing::runCommand(command + (dir / "a").string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const auto second = testing::runCommand(command + (dir / "b").string());
  ASSERT_EQ(second.exit_code, 0) << second.output;

  const io::SeqInfo info = io::readSeqInfo((dir / "a" / "seqinfo.ini").string());
  EXPECT_EQ(info.length, kFrames);
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 360);
  EXPECT_DOUBLE_EQ(info.frame_rate, 15.0);
  for (int f = 1; f <= kFrames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    const cv::Mat image = cv::imread((dir / "a" / "img1" / name).string());
    ASSERT_EQ(image.size(), cv::Size(640, 360)) << name;
    if (f == 1 || f == kFrames) {  // deterministic, to the byte
      EXPECT_EQ(fileBytes(dir / "a" / "img1" / name), fileBytes(dir / "b" / "img1" / name)) << name;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "a" / "img1" / "000031.png"));

  cv::VideoCapture video((dir / "a" / "video.avi").string(), cv::CAP_OPENCV_MJPEG);
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  for (cv::Mat image; video.read(image); ++frames) ASSERT_EQ(image.size(), cv::Size(640, 360));
  EXPECT_EQ(frames, kFrames);

  // The MOT gt is the KITTI gt, frames from 1, with the rendered occlusion in both: KITTI's
  // level, MOT's visibility ratio (KITTI files have no such column).
  const auto kitti = io::readKittiTracks((dir / "a" / "gt.txt").string());
  const auto mot = io::readMotTracks((dir / "a" / "gt" / "gt.txt").string());
  ASSERT_EQ(kitti.size(), mot.size());
  ASSERT_FALSE(mot.empty());
  int occluded = 0;
  for (std::size_t i = 0; i < mot.size(); ++i) {
    EXPECT_EQ(mot[i].frame, kitti[i].frame + 1);
    EXPECT_EQ(mot[i].id, kitti[i].id);
    EXPECT_NEAR(mot[i].box.x1, kitti[i].box.x1, 1e-3);
    EXPECT_TRUE(kitti[i].occluded == 0 || mot[i].visibility < (kitti[i].occluded == 2 ? 0.5 : 0.95)) << i;
    EXPECT_EQ(mot[i].mot_class, *classes().find(kitti[i].type) + 1);
    occluded += kitti[i].occluded > 0;
  }
  EXPECT_GT(occluded, 0);  // six objects in 30 frames meet somewhere
  EXPECT_EQ(fileBytes(dir / "a" / "gt.txt"), fileBytes(dir / "b" / "gt.txt"));
  // scene.txt's command makes the same files again.
  const std::string scene = fileBytes(dir / "a" / "scene.txt");
  EXPECT_NE(scene.find(" --render both --fps 15 --sensor-noise 2 "), std::string::npos) << scene;
}

TEST(CortSynthRender, BadRenderOptionsAreErrors) {
  const auto dir = testing::scratchDir("cort-synth-render-bad");
  const std::string synth = std::string(CORT_SYNTH_BIN) + " --frames 3 --output " + dir.string();
  for (const std::string bad : {" --render gif", " --fps 0", " --fps nan", " --sensor-noise -1",
                                " --preset mix-9-9-9", " --preset crowded --objects 1,1,1"}) {
    const auto run = testing::runCommand(synth + bad);
    EXPECT_EQ(run.exit_code, 2) << bad << ": " << run.output;
  }
  const auto tiny = testing::runCommand(synth + " --render png --width 8 --height 8");
  EXPECT_EQ(tiny.exit_code, 2) << tiny.output;
  EXPECT_NE(tiny.output.find("render size 8x8"), std::string::npos) << tiny.output;
}

}  // namespace
}  // namespace cort::synth
