// Every cort_io reader on the real evaluation data, when CORT_SHARED_DATA points at it (the
// tests skip, saying so, when it does not).

#include "unit/io_test_support.hpp"

namespace cort::io {
namespace {

using namespace cort::io::testing;

// ---- the real evaluation data -----------------------------------------------------------------

// The data folder comes only from CORT_SHARED_DATA so that the suite never depends on where a
// machine happens to keep it.
class SharedDataTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* root = std::getenv("CORT_SHARED_DATA");
    if (root == nullptr || *root == '\0') {
      GTEST_SKIP() << "CORT_SHARED_DATA is not set; point it at the shared data folder (holding "
                      "kitti/ and mot15/) to run the data-driven tests";
    }
    root_ = root;
    std::error_code error;
    if (!fs::is_directory(root_, error)) {
      GTEST_SKIP() << "CORT_SHARED_DATA=" << root_ << " is not a folder; skipping";
    }
  }

  fs::path require(const fs::path& relative) {
    const fs::path path = root_ / relative;
    std::error_code error;
    if (!fs::exists(path, error)) ADD_FAILURE() << path << " is missing under CORT_SHARED_DATA";
    return path;
  }

  fs::path root_;
};

// Rows an independent, naive count finds: the non-blank lines.
std::size_t countNonBlankLines(const fs::path& path) {
  std::ifstream in(path);
  std::size_t count = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++count;
  }
  return count;
}

std::int64_t lastFrame(const std::vector<TrackedBox>& rows) {
  std::int64_t last = -1;
  for (const TrackedBox& row : rows) last = std::max(last, row.frame);
  return last;
}

const ClassNames& allKittiClasses() {
  static const ClassNames classes(
      {"Car", "Van", "Truck", "Pedestrian", "Person", "Cyclist", "Tram", "Misc"});
  return classes;
}

TEST_F(SharedDataTest, KittiLabels) {
  const fs::path folder = require("kitti/label_02");
  for (int seq = 0; seq <= 20; ++seq) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d.txt", seq);
    const std::string path = (folder / name).string();
    SCOPED_TRACE(path);
    const std::vector<TrackedBox> rows = readKittiTracks(path);
    EXPECT_EQ(rows.size(), countNonBlankLines(path));
    std::size_t dont_care = 0;
    for (const TrackedBox& row : rows) {
      EXPECT_TRUE(row.box.isValid());
      EXPECT_GE(row.truncated, -1);
      EXPECT_LE(row.truncated, 2);
      EXPECT_GE(row.occluded, -1);
      EXPECT_LE(row.occluded, 3);
      if (row.type == "DontCare") ++dont_care;
    }
    const DetectionSequence detections = readKittiDetections(path, allKittiClasses());
    EXPECT_EQ(detections.frames.size(), static_cast<std::size_t>(lastFrame(rows) + 1));
    std::size_t detection_count = 0;
    for (const Frame& frame : detections.frames) detection_count += frame.detections.size();
    EXPECT_EQ(detection_count, rows.size() - dont_care);
  }
  const std::string first = (folder / "0000.txt").string();
  const std::vector<TrackedBox> rows = readKittiTracks(first);
  EXPECT_EQ(rows.size(), 1089u);
  EXPECT_EQ(lastFrame(rows), 153);  // 154 frames
  EXPECT_EQ(rows[2].type, "Van");
  EXPECT_EQ(readKittiDetections(first, allKittiClasses()).frames.size(), 154u);
  // A configuration without Van cannot take the raw labels as detections.
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(first, carPedestrian()); }, first, 3,
                               "unknown class 'Van'"));
}

TEST_F(SharedDataTest, PointRcnnDevSplit) {
  const std::string root = require("kitti/detections/pointrcnn").string();
  const std::vector<std::string> expected = {"0000", "0002", "0003", "0004", "0005",
                                             "0007", "0009", "0011", "0017", "0020"};
  EXPECT_EQ(listPointRcnnSequences(root), expected);
  for (const std::string& name : expected) {
    SCOPED_TRACE(name);
    const std::vector<TrackedBox> labels =
        readKittiTracks((root_ / "kitti/label_02" / (name + ".txt")).string());
    const std::int64_t frames = lastFrame(labels) + 1;
    const DetectionSequence sequence =
        readPointRcnnSequence(root, name, pointRcnnClasses(), frames);
    EXPECT_EQ(static_cast<std::int64_t>(sequence.frames.size()), frames);
    std::size_t count = 0;
    for (const Frame& frame : sequence.frames) {
      ClassId previous_rank = -1;
      for (const Detection& detection : frame.detections) {
        EXPECT_TRUE(detection.box.isValid());
        EXPECT_GT(detection.score, 0.0f);
        EXPECT_LE(detection.score, 1.0f);
        // Pedestrian, Car, Cyclist order within the frame.
        const std::string& class_name = pointRcnnClasses().name(detection.class_id);
        const ClassId rank = class_name == "Pedestrian" ? 0 : class_name == "Car" ? 1 : 2;
        EXPECT_GE(rank, previous_rank);
        previous_rank = rank;
      }
      count += frame.detections.size();
    }
    std::size_t lines = 0;
    for (const char* folder : {"Pedestrian", "Car", "Cyclist"}) {
      lines += countNonBlankLines(fs::path(root) / folder / (name + ".txt"));
    }
    EXPECT_EQ(count, lines);
  }
  const DetectionSequence first = readPointRcnnSequence(root, "0000", pointRcnnClasses());
  EXPECT_EQ(first.frames.size(), 154u);
  std::size_t per_class[3] = {0, 0, 0};
  for (const Frame& frame : first.frames) {
    for (const Detection& detection : frame.detections) ++per_class[detection.class_id];
  }
  EXPECT_EQ(per_class[0], 1054u);  // Car
  EXPECT_EQ(per_class[1], 525u);   // Pedestrian
  EXPECT_EQ(per_class[2], 259u);   // Cyclist
  ASSERT_EQ(first.frames[0].detections.size(), 6u);
  EXPECT_EQ(first.frames[0].detections[0].box.x1, 1095.2970);  // first Pedestrian row
  EXPECT_FLOAT_EQ(first.frames[0].detections[2].score, pointRcnnScore(8.2981));  // first Car
}

TEST_F(SharedDataTest, MotChallenge) {
  const fs::path folder = require("mot15");
  std::size_t sequences = 0;
  std::size_t with_detections = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_directory()) continue;
    SCOPED_TRACE(entry.path().string());
    ++sequences;
    const SeqInfo info = readSeqInfo((entry.path() / "seqinfo.ini").string());
    EXPECT_EQ(info.name, entry.path().filename().string());
    EXPECT_GT(info.length, 0);
    EXPECT_GT(info.frame_rate, 0.0);
    EXPECT_GT(info.width, 0);
    EXPECT_GT(info.height, 0);
    const fs::path gt = entry.path() / "gt" / "gt.txt";
    const std::vector<TrackedBox> rows = readMotTracks(gt.string());
    EXPECT_EQ(rows.size(), countNonBlankLines(gt));
    EXPECT_LE(lastFrame(rows), info.length);
    for (const TrackedBox& row : rows) EXPECT_TRUE(row.box.isValid());
    const fs::path det = entry.path() / "det" / "det.txt";
    if (!fs::exists(det)) continue;
    ++with_detections;
    const DetectionSequence sequence = readMotDetections(det.string(), 0, info.length);
    EXPECT_EQ(static_cast<std::int64_t>(sequence.frames.size()), info.length);
    std::size_t count = 0;
    for (const Frame& frame : sequence.frames) count += frame.detections.size();
    EXPECT_EQ(count, countNonBlankLines(det));
  }
  EXPECT_EQ(sequences, 11u);
  EXPECT_EQ(with_detections, 5u);

  const SeqInfo campus = readSeqInfo(require("mot15/TUD-Campus/seqinfo.ini").string());
  EXPECT_EQ(campus.length, 71);
  EXPECT_EQ(campus.frame_rate, 25.0);
  EXPECT_EQ(readMotTracks(require("mot15/TUD-Campus/gt/gt.txt").string()).size(), 359u);
  const DetectionSequence adl =
      readMotDetections(require("mot15/ADL-Rundle-6/det/det.txt").string(), 0, 525);
  std::size_t adl_count = 0;
  for (const Frame& frame : adl.frames) adl_count += frame.detections.size();
  EXPECT_EQ(adl_count, 4325u);
}

TEST_F(SharedDataTest, MetricsReferenceResults) {
  const fs::path kitti = require("metrics-reference/kitti-ciwt");
  std::size_t inverted = 0;
  double max_score = 0.0;
  for (int seq = 0; seq <= 20; ++seq) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d.txt", seq);
    SCOPED_TRACE(name);
    const std::vector<TrackedBox> rows = readKittiTracks((kitti / name).string());
    EXPECT_EQ(rows.size(), countNonBlankLines(kitti / name));
    for (const TrackedBox& row : rows) {
      EXPECT_TRUE(row.type == "Car" || row.type == "Pedestrian") << row.type;
      EXPECT_EQ(row.truncated, -1);
      if (!row.box.isValid()) ++inverted;
      max_score = std::max(max_score, row.score);
    }
  }
  // CIWT clips x2 to the image width but not x1: two rows end up with x2 < x1. They are kept.
  EXPECT_EQ(inverted, 2u);
  EXPECT_GT(max_score, 1.0);  // CIWT scores are not probabilities
  EXPECT_EQ(readKittiTracks((kitti / "0000.txt").string()).size(), 728u);

  for (const char* sequence : {"TUD-Campus", "TUD-Stadtmitte"}) {
    SCOPED_TRACE(sequence);
    const fs::path folder = require(fs::path("metrics-reference/motchallenge") / sequence);
    const std::vector<TrackedBox> results = readMotTracks((folder / "test.txt").string());
    EXPECT_EQ(results.size(), countNonBlankLines(folder / "test.txt"));
    EXPECT_EQ(readMotTracks((folder / "gt.txt").string()).size(),
              countNonBlankLines(folder / "gt.txt"));
  }
  EXPECT_EQ(
      readMotTracks(require("metrics-reference/motchallenge/TUD-Campus/test.txt").string()).size(),
      222u);
  EXPECT_EQ(
      readMotTracks(require("metrics-reference/motchallenge/TUD-Stadtmitte/test.txt").string())
          .size(),
      749u);
}

}  // namespace
}  // namespace cort::io
