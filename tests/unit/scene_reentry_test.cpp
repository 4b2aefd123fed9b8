// cort::synth scenes with re-entry (SceneSpec::reentry_rate) and non-linear motion (turn_rate,
// acceleration). Known properties: a re-entering object keeps its id, class, identity vector and
// rendered colours, and its ground truth has a gap of the configured absence; re-entry only adds
// rows, the other objects' rows stay bit for bit; turning objects do not move on straight lines
// and accelerating ones change speed, while the defaults move straight at a steady cruise; the
// same seed gives the same scene; bad values are errors naming the field; cort-synth's options,
// preset and scene.txt.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "cort/synth/scene_renderer.hpp"
#include "cort/synth/synthetic_scene.hpp"
#include "integration/run_command.hpp"

namespace cort::synth {
namespace {

const ClassNames kClasses({"Car", "Pedestrian", "Cyclist"});

SceneSpec reentrySpec() {
  SceneSpec spec;
  spec.objects_per_class = {2, 2, 2};
  spec.frames = 600;
  spec.reentry_rate = 1.0;
  spec.reentry_min_absence = 5;
  spec.reentry_max_absence = 15;
  return spec;
}

// Exact detections: a detection's box is its object's clipped box and its embedding the
// object's identity vector, so both can be matched to ground truth.
SceneSpec exact(SceneSpec spec) {
  spec.miss_rate = 0.0;
  spec.occlusion_rate = 0.0;
  spec.false_positive_rate = 0.0;
  spec.box_noise = 0.0;
  spec.embedding_noise = 0.0;
  return spec;
}

// Rows per id, in frame order.
std::map<std::int64_t, std::vector<io::TrackedBox>> rowsById(const Scene& scene) {
  std::map<std::int64_t, std::vector<io::TrackedBox>> rows;
  for (const io::TrackedBox& row : scene.ground_truth) rows[row.id].push_back(row);
  return rows;
}

// The embedding of the detection whose box is `box` in frame `frame` (exact scenes).
std::vector<float> embeddingAt(const Scene& scene, std::int64_t frame, const Box& box) {
  const Frame& f = scene.detections.frames.at(static_cast<std::size_t>(frame));
  for (std::size_t i = 0; i < f.detections.size(); ++i) {
    if (f.detections[i].box == box) {
      const auto row = f.embeddings.row(static_cast<Eigen::Index>(i));
      return std::vector<float>(row.data(), row.data() + row.size());
    }
  }
  return {};
}

// The colours an object is drawn in, alone on the background and without sensor noise.
std::set<std::tuple<int, int, int>> coloursOf(const io::TrackedBox& row) {
  const SceneRenderer renderer(1242, 375, kClasses, {1, 0.0});
  const cv::Mat background = renderer.render(0, {}).image;
  const cv::Mat drawn = renderer.render(0, {row}).image;
  std::set<std::tuple<int, int, int>> colours;
  for (int y = 0; y < drawn.rows; ++y)
    for (int x = 0; x < drawn.cols; ++x) {
      const cv::Vec3b p = drawn.at<cv::Vec3b>(y, x);
      if (p != background.at<cv::Vec3b>(y, x)) colours.insert({p[0], p[1], p[2]});
    }
  return colours;
}

struct Gap {
  io::TrackedBox before, after;  // the last row before the gap and the first after it
};

std::vector<Gap> gapsOf(const Scene& scene) {
  std::vector<Gap> gaps;
  for (const auto& [id, rows] : rowsById(scene))
    for (std::size_t i = 1; i < rows.size(); ++i)
      if (rows[i].frame != rows[i - 1].frame + 1) gaps.push_back({rows[i - 1], rows[i]});
  return gaps;
}

TEST(SceneReentry, AReenteringObjectKeepsItsIdClassIdentityAndColoursAndItsGroundTruthHasAGap) {
  const Scene scene = generateScene(exact(reentrySpec()), kClasses);
  const std::vector<Gap> gaps = gapsOf(scene);
  ASSERT_GE(gaps.size(), 5u) << "objects did not come back";
  for (const Gap& gap : gaps) {
    const std::int64_t absent = gap.after.frame - gap.before.frame - 1;
    // Gone in the frame after its last row, back `absence` frames later.
    EXPECT_GE(absent, 5) << "id " << gap.before.id;
    EXPECT_LE(absent, 15) << "id " << gap.before.id;
    EXPECT_EQ(gap.before.type, gap.after.type);
    // It enters at an edge: partly outside the image.
    EXPECT_TRUE(gap.after.box.x1 == 0.0 || gap.after.box.x2 == 1242.0) << "id " << gap.after.id;
    const std::vector<float> before = embeddingAt(scene, gap.before.frame, gap.before.box);
    ASSERT_FALSE(before.empty());
    EXPECT_EQ(before, embeddingAt(scene, gap.after.frame, gap.after.box)) << "id " << gap.before.id;
  }
  // Rendered, it wears the same colours before and after (its largest view on either side of
  // the gap), and not another object's.
  const Gap& first = gaps.front();
  const auto rows = rowsById(scene);
  const auto largest = [&](bool after) {
    io::TrackedBox best;
    for (const io::TrackedBox& row : rows.at(first.before.id))
      if ((after ? row.frame >= first.after.frame : row.frame <= first.before.frame) && row.box.area() > best.box.area())
        best = row;
    return best;
  };
  const auto colours = coloursOf(largest(false));
  EXPECT_GE(colours.size(), 2u);
  EXPECT_EQ(colours, coloursOf(largest(true)));
  io::TrackedBox other = largest(true);
  other.id = gaps.back().before.id == first.before.id ? gaps[1].before.id : gaps.back().before.id;
  ASSERT_NE(other.id, first.before.id);
  EXPECT_NE(colours, coloursOf(other));
}

TEST(SceneReentry, ReentryOnlyAddsRowsTheOtherObjectsStayBitForBit) {
  SceneSpec spec = reentrySpec();
  spec.reentry_rate = 0.0;
  const Scene without = generateScene(spec, kClasses);
  const Scene with = generateScene(reentrySpec(), kClasses);
  std::map<std::pair<std::int64_t, std::int64_t>, io::TrackedBox> rows;  // (frame, id)
  for (const io::TrackedBox& row : with.ground_truth) rows[{row.frame, row.id}] = row;
  ASSERT_GT(with.ground_truth.size(), without.ground_truth.size());
  for (const io::TrackedBox& row : without.ground_truth) {
    const auto it = rows.find({row.frame, row.id});
    ASSERT_NE(it, rows.end()) << "frame " << row.frame << " id " << row.id;
    EXPECT_EQ(it->second.box, row.box);
    EXPECT_EQ(it->second.visibility, row.visibility);
    EXPECT_EQ(it->second.occluded, row.occluded);
  }
  // No new identity: the added rows are objects that were in the scene before.
  std::set<std::int64_t> ids;
  for (const io::TrackedBox& row : without.ground_truth) ids.insert(row.id);
  for (const io::TrackedBox& row : with.ground_truth) EXPECT_EQ(ids.count(row.id), 1u) << row.id;
  // Returning objects are at most as many as the scene's six.
  std::map<std::int64_t, int> per_frame;
  for (const io::TrackedBox& row : with.ground_truth) ++per_frame[row.frame];
  for (const auto& [frame, count] : per_frame) EXPECT_LE(count, 12) << "frame " << frame;
}

TEST(SceneReentry, TheSameSeedGivesTheSameSceneAndTheFieldsChangeIt) {
  SceneSpec spec = reentrySpec();
  spec.turn_rate = 0.02;
  spec.acceleration = 0.02;
  const Scene first = generateScene(spec, kClasses);
  const Scene second = generateScene(spec, kClasses);
  ASSERT_EQ(first.ground_truth.size(), second.ground_truth.size());
  for (std::size_t i = 0; i < first.ground_truth.size(); ++i) {
    EXPECT_EQ(first.ground_truth[i].box, second.ground_truth[i].box);
    EXPECT_EQ(first.ground_truth[i].id, second.ground_truth[i].id);
  }
  ASSERT_EQ(first.detections.frames.size(), second.detections.frames.size());
  for (std::size_t f = 0; f < first.detections.frames.size(); ++f) {
    const Frame &a = first.detections.frames[f], &b = second.detections.frames[f];
    ASSERT_EQ(a.detections.size(), b.detections.size());
    for (std::size_t i = 0; i < a.detections.size(); ++i) EXPECT_EQ(a.detections[i].box, b.detections[i].box);
    EXPECT_TRUE(a.embeddings == b.embeddings);
  }
  SceneSpec straight = spec;
  straight.turn_rate = straight.acceleration = 0.0;
  EXPECT_NE(generateScene(straight, kClasses).ground_truth[50].box, first.ground_truth[50].box);
}

// For every object wholly in view for `length` frames or more from frame 0 on: the change of
// heading (radians) and of speed (pixels per frame) between its first and last `window` frames.
struct Manoeuvre {
  double turn, speed_change;
};
std::vector<Manoeuvre> manoeuvresOf(const Scene& scene, std::size_t length, std::size_t window) {
  std::vector<Manoeuvre> found;
  for (const auto& [id, rows] : rowsById(scene)) {
    std::size_t n = 0;
    while (n < rows.size() && rows[n].truncated == 0 && rows[n].frame == static_cast<std::int64_t>(n)) ++n;
    if (n < length) continue;
    const auto centre = [&](std::size_t i) {
      return std::pair{(rows[i].box.x1 + rows[i].box.x2) / 2, (rows[i].box.y1 + rows[i].box.y2) / 2};
    };
    const auto [ax, ay] = centre(0);
    const auto [bx, by] = centre(window);
    const auto [cx, cy] = centre(n - 1 - window);
    const auto [dx, dy] = centre(n - 1);
    double turn = std::fabs(std::atan2(dy - cy, dx - cx) - std::atan2(by - ay, bx - ax));
    if (turn > M_PI) turn = 2 * M_PI - turn;
    found.push_back({turn, std::fabs(std::hypot(dx - cx, dy - cy) - std::hypot(bx - ax, by - ay)) / window});
  }
  return found;
}

TEST(SceneMotion, TurningObjectsDoNotMoveOnStraightLinesAndAcceleratingOnesChangeSpeed) {
  SceneSpec spec;
  spec.objects_per_class = {6, 6, 6};
  spec.frames = 120;
  spec.width = 4000;  // wide, so that objects stay in view long enough to measure
  const auto measure = [&](double turn_rate, double acceleration) {
    SceneSpec s = spec;
    s.turn_rate = turn_rate;
    s.acceleration = acceleration;
    return manoeuvresOf(generateScene(s, kClasses), 100, 20);
  };
  const auto count = [](const std::vector<Manoeuvre>& all, auto predicate) {
    int n = 0;
    for (const Manoeuvre& m : all) n += predicate(m) ? 1 : 0;
    return n;
  };
  const auto turned = [](const Manoeuvre& m) { return m.turn > 0.3; };
  const auto sped = [](const Manoeuvre& m) { return m.speed_change > 1.5; };

  const std::vector<Manoeuvre> straight = measure(0.0, 0.0);
  ASSERT_GE(straight.size(), 8u);
  EXPECT_EQ(count(straight, turned), 0);
  EXPECT_EQ(count(straight, sped), 0);

  const std::vector<Manoeuvre> turning = measure(0.05, 0.0);
  ASSERT_GE(turning.size(), 8u);
  EXPECT_GE(count(turning, turned) * 2, static_cast<int>(turning.size())) << "fewer than half turned";

  const std::vector<Manoeuvre> accelerating = measure(0.0, 0.05);
  ASSERT_GE(accelerating.size(), 8u);
  EXPECT_GE(count(accelerating, sped) * 2, static_cast<int>(accelerating.size())) << "fewer than half changed speed";
  EXPECT_EQ(count(accelerating, turned), 0);
}

TEST(SceneReentry, BadValuesAreErrorsNamingTheField) {
  const auto expectRejected = [](SceneSpec spec, const std::string& field) {
    try {
      validateSceneSpec(spec, kClasses);
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  SceneSpec spec = reentrySpec();
  spec.reentry_rate = 1.5;
  expectRejected(spec, "reentry_rate");
  spec = reentrySpec();
  spec.reentry_min_absence = 0;
  expectRejected(spec, "reentry_min_absence");
  spec = reentrySpec();
  spec.reentry_min_absence = 30;
  expectRejected(spec, "reentry_max_absence");
  spec = reentrySpec();
  spec.turn_rate = std::nan("");
  expectRejected(spec, "turn_rate");
  spec = reentrySpec();
  spec.acceleration = 2.0;
  expectRejected(spec, "acceleration");
}

TEST(CortSynthReentry, OptionsPresetAndSceneText) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cort-synth-options-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string synth = CORT_SYNTH_BIN;
  // Without the options scene.txt names none of them.
  ASSERT_EQ(testing::runCommand(synth + " --frames 10 --output " + (dir / "plain").string()).exit_code, 0);
  const std::string plain = testing::readFile(dir / "plain" / "scene.txt");
  EXPECT_EQ(plain.find("reentry"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("turn"), std::string::npos) << plain;
  // The preset's values, and the command in scene.txt reproduces the files.
  ASSERT_EQ(testing::runCommand(synth + " --preset reentry --frames 300 --output " + (dir / "a").string()).exit_code, 0);
  const std::string text = testing::readFile(dir / "a" / "scene.txt");
  EXPECT_NE(text.find("reentry_rate: 0.8\nreentry_absence: 20..80 frames\nturn_rate: 0.01\nacceleration: 0.02\n"),
            std::string::npos) << text;
  const std::string command = text.substr(text.find("command: ") + 9, text.find('\n', text.find("command: ")) - text.find("command: ") - 9);
  const std::string again = synth + command.substr(std::string("cort-synth").size());
  const std::string moved = again.substr(0, again.rfind("--output")) + "--output " + (dir / "b").string();
  ASSERT_EQ(testing::runCommand(moved).exit_code, 0) << moved;
  EXPECT_EQ(testing::readFile(dir / "a" / "gt.txt"), testing::readFile(dir / "b" / "gt.txt"));
  EXPECT_EQ(testing::readFile(dir / "a" / "detections.txt"), testing::readFile(dir / "b" / "detections.txt"));
  // Bad values are exit 2 naming the option.
  for (const char* bad : {"--reentry-rate 2", "--reentry-absence 5", "--reentry-absence 9,3", "--turn-rate 1",
                          "--acceleration -1"}) {
    const auto result = testing::runCommand(synth + " " + bad + " --output " + (dir / "bad").string());
    EXPECT_EQ(result.exit_code, 2) << bad << ": " << result.output;
    EXPECT_NE(result.output.find(std::string(bad).substr(2, 8)), std::string::npos) << bad << ": " << result.output;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cort::synth
