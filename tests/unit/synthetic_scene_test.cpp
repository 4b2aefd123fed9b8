#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "cort/tracker/class_names.hpp"
#include "cort/io/formats.hpp"
#include "cort/synth/synthetic_scene.hpp"

namespace cort::synth {
namespace {

const ClassNames kKittiClasses({"Car", "Pedestrian", "Cyclist"});

SceneSpec smallSpec() {
  SceneSpec spec;
  spec.objects_per_class = {4, 3, 2};
  spec.frames = 120;
  return spec;
}

// Every number of a scene, in order, as raw bits: equal sequences mean identical scenes.
std::vector<std::uint64_t> flatten(const Scene& scene) {
  std::vector<std::uint64_t> values;
  const auto add = [&](double value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    values.push_back(bits);
  };
  const auto addBox = [&](const Box& box) {
    add(box.x1);
    add(box.y1);
    add(box.x2);
    add(box.y2);
  };
  add(static_cast<double>(scene.detections.first_frame));
  for (const Frame& frame : scene.detections.frames) {
    add(static_cast<double>(frame.number));
    add(static_cast<double>(frame.detections.size()));
    for (const Detection& detection : frame.detections) {
      add(detection.class_id);
      add(detection.score);
      addBox(detection.box);
    }
    add(static_cast<double>(frame.embeddings.rows()));
    add(static_cast<double>(frame.embeddings.cols()));
    for (Eigen::Index i = 0; i < frame.embeddings.size(); ++i) add(frame.embeddings.data()[i]);
  }
  for (const io::TrackedBox& row : scene.ground_truth) {
    add(static_cast<double>(row.frame));
    add(static_cast<double>(row.id));
    for (char c : row.type) add(c);
    addBox(row.box);
    add(row.score);
    add(row.visibility);
    add(row.truncated);
    add(row.occluded);
  }
  return values;
}

std::uint64_t fnv1a(const std::vector<std::uint64_t>& values) {
  std::uint64_t hash = 1469598103934665603ull;
  for (std::uint64_t value : values) {
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (value >> (8 * byte)) & 0xffu;
      hash *= 1099511628211ull;
    }
  }
  return hash;
}

std::size_t countDetections(const Scene& scene) {
  std::size_t count = 0;
  for (const Frame& frame : scene.detections.frames) count += frame.detections.size();
  return count;
}

TEST(SyntheticScene, SameSeedGivesIdenticalScenes) {
  const Scene first = generateScene(smallSpec(), kKittiClasses);
  const Scene second = generateScene(smallSpec(), kKittiClasses);
  EXPECT_EQ(flatten(first), flatten(second));
}

TEST(SyntheticScene, DifferentSeedGivesDifferentScene) {
  SceneSpec other = smallSpec();
  other.seed = 2;
  const Scene first = generateScene(smallSpec(), kKittiClasses);
  const Scene second = generateScene(other, kKittiClasses);
  EXPECT_NE(flatten(first), flatten(second));
  ASSERT_FALSE(first.ground_truth.empty());
  ASSERT_FALSE(second.ground_truth.empty());
  EXPECT_NE(first.ground_truth[0].box, second.ground_truth[0].box);
}

// Pins the generator's output bit for bit. The generator uses only IEEE arithmetic (and is built
// with -ffp-contract=off: with -march=native and FMA contraction this hash does change), so it is
// the same on every platform; a change here means scenes changed. Update the constant only for an
// intended change of the model, and say so: demos and benchmarks built on it change too.
TEST(SyntheticScene, OutputIsPinned) {
  const Scene scene = generateScene(smallSpec(), kKittiClasses);
  EXPECT_EQ(fnv1a(flatten(scene)), 14112756498848684849ull) << "scene output changed";
}

TEST(SyntheticScene, FramesAreConsecutiveFromZero) {
  const Scene scene = generateScene(smallSpec(), kKittiClasses);
  EXPECT_EQ(scene.detections.first_frame, 0);
  ASSERT_EQ(scene.detections.frames.size(), 120u);
  for (std::size_t i = 0; i < scene.detections.frames.size(); ++i) {
    EXPECT_EQ(scene.detections.frames[i].number, static_cast<std::int64_t>(i));
  }
}

TEST(SyntheticScene, ConcurrentObjectsPerClassAreConstant) {
  SceneSpec spec = smallSpec();
  spec.objects_per_class = {6, 0, 2};
  spec.frames = 400;  // long enough for objects to leave and be replaced
  const Scene scene = generateScene(spec, kKittiClasses);

  std::map<std::pair<std::int64_t, std::string>, int> rows_per_frame_and_class;
  std::set<std::int64_t> identities;
  std::map<std::int64_t, std::string> class_of_identity;
  for (const io::TrackedBox& row : scene.ground_truth) {
    ++rows_per_frame_and_class[{row.frame, row.type}];
    identities.insert(row.id);
    EXPECT_GE(row.id, 1);
    // An identity never changes class.
    const auto [it, inserted] = class_of_identity.emplace(row.id, row.type);
    EXPECT_EQ(it->second, row.type);
    // Ground truth is clipped to the image and has some visible area: entering objects are
    // partly visible from their first frame on.
    EXPECT_TRUE(row.box.isValid());
    EXPECT_GT(row.box.area(), 0.0);
    EXPECT_GE(row.box.x1, 0.0);
    EXPECT_LE(row.box.x2, spec.width);
    EXPECT_GE(row.box.y1, 0.0);
    EXPECT_LE(row.box.y2, spec.height);
    EXPECT_TRUE(row.occluded == 0 || row.occluded == 2);
  }
  for (std::int64_t frame = 0; frame < spec.frames; ++frame) {
    EXPECT_EQ((rows_per_frame_and_class[{frame, "Car"}]), 6) << "frame " << frame;
    EXPECT_EQ((rows_per_frame_and_class[{frame, "Pedestrian"}]), 0) << "frame " << frame;
    EXPECT_EQ((rows_per_frame_and_class[{frame, "Cyclist"}]), 2) << "frame " << frame;
  }
  EXPECT_GT(identities.size(), 8u) << "no object left the image in 400 frames";
  // Ids are dense: every identity 1..N appears.
  EXPECT_EQ(*identities.begin(), 1);
  EXPECT_EQ(*identities.rbegin(), static_cast<std::int64_t>(identities.size()));
}

TEST(SyntheticScene, DetectionsAreValidAndInsideTheImage) {
  SceneSpec spec = smallSpec();
  spec.box_noise = 0.5;              // crossed corners and boxes pushed off the image
  spec.false_positive_rate = 3.0;    // a mean, may exceed 1
  spec.width = 300;
  spec.height = 200;
  const Scene scene = generateScene(spec, kKittiClasses);
  ASSERT_GT(countDetections(scene), 0u);
  for (const Frame& frame : scene.detections.frames) {
    for (const Detection& detection : frame.detections) {
      EXPECT_TRUE(detection.box.isValid());
      EXPECT_GT(detection.box.area(), 0.0);
      EXPECT_GE(detection.box.x1, 0.0);
      EXPECT_LE(detection.box.x2, spec.width);
      EXPECT_GE(detection.box.y1, 0.0);
      EXPECT_LE(detection.box.y2, spec.height);
      EXPECT_GE(detection.class_id, 0);
      EXPECT_LT(detection.class_id, 3);
      EXPECT_GE(detection.score, 0.05f);
      EXPECT_LE(detection.score, 1.0f);
    }
  }
}

TEST(SyntheticScene, EmbeddingsHaveOneRowPerDetection) {
  SceneSpec spec = smallSpec();
  spec.embedding_dim = 8;
  const Scene scene = generateScene(spec, kKittiClasses);
  for (const Frame& frame : scene.detections.frames) {
    EXPECT_EQ(frame.embeddings.rows(), static_cast<Eigen::Index>(frame.detections.size()));
    EXPECT_EQ(frame.embeddings.cols(), 8);
    EXPECT_TRUE(frame.embeddings.allFinite());
  }

  spec.embedding_dim = 0;
  const Scene without = generateScene(spec, kKittiClasses);
  for (const Frame& frame : without.detections.frames) EXPECT_FALSE(frame.hasEmbeddings());
}

// Statistical sanity of the hand-written samplers: miss probability, Poisson mean, normal std.
TEST(SyntheticScene, RatesAndNoiseHaveTheRequestedMagnitudes) {
  SceneSpec spec = smallSpec();
  spec.frames = 400;
  spec.miss_rate = 0.2;
  spec.occlusion_rate = 0.0;
  spec.false_positive_rate = 0.0;
  spec.box_noise = 0.0;  // no detection is clipped away, so only misses remove detections
  spec.embedding_dim = 16;
  spec.embedding_noise = 0.15;
  const Scene scene = generateScene(spec, kKittiClasses);
  const double detected = static_cast<double>(countDetections(scene));
  const double visible = static_cast<double>(scene.ground_truth.size());
  EXPECT_NEAR(detected / visible, 0.8, 0.02);
  // |identity + noise|^2 has mean 1 + dim * sigma^2.
  double norm2_sum = 0.0;
  for (const Frame& frame : scene.detections.frames) {
    norm2_sum += frame.embeddings.cast<double>().rowwise().squaredNorm().sum();
  }
  EXPECT_NEAR(norm2_sum / detected, 1.0 + 16 * 0.15 * 0.15, 0.02);

  spec.miss_rate = 0.0;
  spec.false_positive_rate = 2.5;
  const Scene with_false_positives = generateScene(spec, kKittiClasses);
  double false_positives = 0.0;
  for (const Frame& frame : with_false_positives.detections.frames) {
    for (const Detection& detection : frame.detections) false_positives += detection.score < 0.5f;
  }
  EXPECT_NEAR(false_positives / spec.frames, 2.5, 0.25);
}

TEST(SyntheticScene, MissRateDoesNotChangeTheGroundTruth) {
  SceneSpec spec = smallSpec();
  const Scene base = generateScene(spec, kKittiClasses);
  spec.miss_rate = 0.5;
  spec.false_positive_rate = 0.0;
  const Scene other = generateScene(spec, kKittiClasses);
  ASSERT_EQ(base.ground_truth.size(), other.ground_truth.size());
  for (std::size_t i = 0; i < base.ground_truth.size(); ++i) {
    EXPECT_EQ(base.ground_truth[i].id, other.ground_truth[i].id);
    EXPECT_EQ(base.ground_truth[i].box, other.ground_truth[i].box);
  }
  EXPECT_LT(countDetections(other), countDetections(base));
}

TEST(SyntheticScene, DetectionOrderDoesNotFollowIdentities) {
  // With no noise sources, objects in generation order would be classes 0,0,0,0,1,1,1,2,2.
  SceneSpec spec = smallSpec();
  spec.miss_rate = 0.0;
  spec.occlusion_rate = 0.0;
  spec.false_positive_rate = 0.0;
  const Scene scene = generateScene(spec, kKittiClasses);
  int frames_in_class_order = 0;
  for (const Frame& frame : scene.detections.frames) {
    bool sorted = true;
    for (std::size_t i = 1; i < frame.detections.size(); ++i) {
      sorted = sorted && frame.detections[i - 1].class_id <= frame.detections[i].class_id;
    }
    frames_in_class_order += sorted;
  }
  EXPECT_LT(frames_in_class_order, 5);
}

TEST(SyntheticScene, FullFlickerMapsEveryTrueDetectionOfTheClass) {
  const ClassNames classes({"Car", "Van", "Pedestrian"});
  SceneSpec spec;
  spec.objects_per_class = {4, 2, 3};
  spec.frames = 100;
  spec.flicker_to = {1, -1, -1};  // Car -> Van
  spec.flicker_rate = 0.0;
  const Scene steady = generateScene(spec, classes);
  spec.flicker_rate = 1.0;
  const Scene flickering = generateScene(spec, classes);

  // The flicker draws are made whatever the rate, so both scenes have the same detections in the
  // same order, differing only in the reported class.
  ASSERT_EQ(steady.detections.frames.size(), flickering.detections.frames.size());
  int flickered = 0;
  for (std::size_t f = 0; f < steady.detections.frames.size(); ++f) {
    const std::vector<Detection>& before = steady.detections.frames[f].detections;
    const std::vector<Detection>& after = flickering.detections.frames[f].detections;
    ASSERT_EQ(before.size(), after.size());
    for (std::size_t i = 0; i < before.size(); ++i) {
      EXPECT_EQ(before[i].box, after[i].box);
      EXPECT_EQ(before[i].score, after[i].score);
      const bool true_detection = before[i].score >= 0.5f;  // false positives score < 0.5
      if (true_detection && before[i].class_id == 0) {
        EXPECT_EQ(after[i].class_id, 1);
        ++flickered;
      } else {
        EXPECT_EQ(after[i].class_id, before[i].class_id);
      }
      if (true_detection) {
        EXPECT_NE(after[i].class_id, 0);
      }
    }
  }
  EXPECT_GT(flickered, 100);
}

// The written files read back with the project's readers (zero-area-after-rounding boxes,
// empty frames and the shuffled order included).
TEST(SyntheticScene, WrittenFilesReadBack) {
  SceneSpec spec = smallSpec();
  spec.embedding_dim = 4;
  const Scene scene = generateScene(spec, kKittiClasses);
  const std::filesystem::path directory =
      std::filesystem::path(::testing::TempDir()) / "cort_synth_written_files_read_back";
  std::filesystem::create_directories(directory);
  {
    std::ofstream detections(directory / "detections.txt");
    io::writeKittiDetections(detections, scene.detections, kKittiClasses);
    std::ofstream embeddings(directory / "embeddings.csv");
    io::writeEmbeddings(embeddings, scene.detections);
    std::ofstream gt(directory / "gt.txt");
    io::writeKittiTracks(gt, scene.ground_truth);
  }
  io::DetectionSequence read = io::readKittiDetections((directory / "detections.txt").string(),
                                                       kKittiClasses, spec.frames);
  io::readEmbeddings((directory / "embeddings.csv").string(), read);
  const std::vector<io::TrackedBox> gt = io::readKittiTracks((directory / "gt.txt").string());
  std::filesystem::remove_all(directory);

  ASSERT_EQ(read.frames.size(), scene.detections.frames.size());
  for (std::size_t f = 0; f < read.frames.size(); ++f) {
    const Frame& original = scene.detections.frames[f];
    ASSERT_EQ(read.frames[f].detections.size(), original.detections.size());
    for (std::size_t i = 0; i < original.detections.size(); ++i) {
      EXPECT_EQ(read.frames[f].detections[i].class_id, original.detections[i].class_id);
      EXPECT_NEAR(read.frames[f].detections[i].box.x1, original.detections[i].box.x1, 1e-6);
    }
    if (!original.detections.empty()) {
      EXPECT_TRUE(read.frames[f].embeddings.isApprox(original.embeddings, 1e-5f));
    }
  }
  ASSERT_EQ(gt.size(), scene.ground_truth.size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_EQ(gt[i].id, scene.ground_truth[i].id);
    EXPECT_EQ(gt[i].occluded, scene.ground_truth[i].occluded);
  }
}

TEST(SyntheticScene, InvalidSpecsAreRejected) {
  const auto expectRejected = [](SceneSpec spec, const std::string& field) {
    try {
      generateScene(spec, kKittiClasses);
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  SceneSpec spec = smallSpec();
  spec.objects_per_class = {4, -1, 2};
  expectRejected(spec, "objects_per_class");
  spec = smallSpec();
  spec.objects_per_class = {4, 3};
  expectRejected(spec, "objects_per_class");
  spec = smallSpec();
  spec.frames = 0;
  expectRejected(spec, "frames");
  spec = smallSpec();
  spec.miss_rate = 1.5;
  expectRejected(spec, "miss_rate");
  spec = smallSpec();
  spec.occlusion_rate = -0.1;
  expectRejected(spec, "occlusion_rate");
  spec = smallSpec();
  spec.flicker_rate = std::nan("");
  expectRejected(spec, "flicker_rate");
  spec = smallSpec();
  spec.false_positive_rate = -1.0;
  expectRejected(spec, "false_positive_rate");
  spec = smallSpec();
  spec.flicker_to = {1, -1};
  expectRejected(spec, "flicker_to");
  spec = smallSpec();
  spec.flicker_to = {3, -1, -1};
  expectRejected(spec, "flicker_to");
  spec = smallSpec();
  spec.flicker_to = {-2, -1, -1};
  expectRejected(spec, "flicker_to");
  spec = smallSpec();
  spec.width = 0.0;
  expectRejected(spec, "width");
  spec = smallSpec();
  spec.box_noise = INFINITY;
  expectRejected(spec, "box_noise");
  spec = smallSpec();
  spec.embedding_dim = -1;
  expectRejected(spec, "embedding_dim");
  spec = smallSpec();
  spec.objects_per_class = {kMaxObjectsPerClass, kMaxObjectsPerClass, 0};
  spec.frames = kMaxFrames;
  expectRejected(spec, "object-frames");

  EXPECT_THROW(generateScene(smallSpec(), ClassNames()), std::invalid_argument);
}

}  // namespace
}  // namespace cort::synth
