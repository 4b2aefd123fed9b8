// Tests of cort_io's embeddings CSV reader, and of every writer through a round trip.

#include "unit/io_test_support.hpp"

namespace cort::io {
namespace {

using namespace cort::io::testing;

// ---- embeddings -------------------------------------------------------------------------------

// Frames 5, 6, 7 with 2, 0 and 1 detections.
DetectionSequence threeFrames() {
  DetectionSequence sequence;
  sequence.first_frame = 5;
  sequence.frames.resize(3);
  for (std::size_t i = 0; i < 3; ++i) sequence.frames[i].number = 5 + static_cast<int>(i);
  sequence.frames[0].detections.resize(2);
  sequence.frames[2].detections.resize(1);
  return sequence;
}

TEST(EmbeddingsTest, FillsCoveredFramesOnly) {
  TempDir dir;
  const std::string path = dir.write("emb.csv",
                                     "5,1,0.5,0.25,-1\r\n"
                                     "\r\n"
                                     "5,0,1,2,3e-2\r\n");
  DetectionSequence sequence = threeFrames();
  sequence.frames[2].embeddings = EmbeddingMatrix::Ones(1, 3);  // stale: must be cleared
  readEmbeddings(path, sequence);
  const EmbeddingMatrix& frame5 = sequence.frames[0].embeddings;
  ASSERT_EQ(frame5.rows(), 2);
  ASSERT_EQ(frame5.cols(), 3);
  EXPECT_EQ(frame5(0, 0), 1.0f);
  EXPECT_EQ(frame5(0, 1), 2.0f);
  EXPECT_EQ(frame5(0, 2), 0.03f);
  EXPECT_EQ(frame5(1, 0), 0.5f);
  EXPECT_EQ(frame5(1, 1), 0.25f);
  EXPECT_EQ(frame5(1, 2), -1.0f);
  EXPECT_FALSE(sequence.frames[1].hasEmbeddings());
  EXPECT_FALSE(sequence.frames[2].hasEmbeddings());
}

TEST(EmbeddingsTest, Errors) {
  TempDir dir;
  struct Case {
    const char* contents;
    std::size_t line;
    const char* word;
  };
  const Case cases[] = {
      {"5,0,1,2\n5,2,1,2\n", 2, "index 2 is out of range"},
      {"7,-1,1,2\n", 1, "out of range"},
      {"6,0,1,2\n", 1, "out of range: frame 6 has 0 detections"},
      {"5,0,1,2\n5,1,1,2,3\n", 2, "inconsistent dimension"},
      {"5,0,1,2\n7,0,1,2\n", 1, "partly covered"},
      {"7,0,1,2\n5,1,1,2\n", 2, "index 0 missing"},
      {"5,0,1,2\n5,0,1,2\n5,1,1,2\n", 2, "duplicate row"},
      {"5,0,1,2\n5,1,nan,2\n", 2, "not finite"},
      {"5,0,1,2\n5,1,1,1e39\n", 2, "out of range"},
      {"5,0,1,x\n5,1,1,2\n", 1, "not a number"},
      {"4,0,1,2\n", 1, "not in the sequence"},
      {"5,0\n", 1, "at least 3"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.contents);
    const std::string path = dir.write("emb.csv", c.contents);
    DetectionSequence sequence = threeFrames();
    sequence.frames[2].embeddings = EmbeddingMatrix::Ones(1, 4);
    EXPECT_TRUE(throwsParseError([&] { readEmbeddings(path, sequence); }, path, c.line, c.word));
    // Validation happens before anything is stored.
    EXPECT_FALSE(sequence.frames[0].hasEmbeddings());
    EXPECT_EQ(sequence.frames[2].embeddings.cols(), 4);
  }
  DetectionSequence sequence = threeFrames();
  const std::string missing = dir.path("missing.csv");
  EXPECT_TRUE(
      throwsParseError([&] { readEmbeddings(missing, sequence); }, missing, 0, "not found"));
}

// ---- writers and round trips ------------------------------------------------------------------

DetectionSequence sampleSequence(std::int64_t first_frame) {
  DetectionSequence sequence;
  sequence.name = "sample";
  sequence.first_frame = first_frame;
  sequence.frames.resize(4);
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) {
    sequence.frames[i].number = first_frame + static_cast<std::int64_t>(i);
  }
  sequence.frames[0].detections = {makeDetection(1, 0.987654f, {10.25, 20.5, 110.125, 220.75}),
                                   makeDetection(0, 0.5f, {0, 0, 0, 0})};
  sequence.frames[2].detections = {makeDetection(0, 0.0123f, {-5.5, 3.333333, 7.777777, 9.1})};
  sequence.frames[3].detections = {makeDetection(1, 1.0f, {1241.9999, 374.0001, 1242, 375})};
  return sequence;
}

TEST(RoundTripTest, MotDetections) {
  TempDir dir;
  const DetectionSequence original = sampleSequence(1);
  std::ostringstream out;
  writeMotDetections(out, original);
  const std::string path = dir.write("det.txt", out.str());
  const DetectionSequence read = readMotDetections(path, 1);
  expectSequencesNear(read, original, 1e-3, 1e-6, /*compare_classes=*/false);
  EXPECT_EQ(out.str().substr(0, out.str().find('\n')),
            "1,-1,10.250,20.500,99.875,200.250,0.987654,-1,-1,-1");
}

TEST(RoundTripTest, MotTracks) {
  TempDir dir;
  std::vector<TrackedBox> original(3);
  original[0].frame = 1;
  original[0].id = 4;
  original[0].box = {1.5, 2.5, 10.5, 20.5};
  original[1].frame = 1;
  original[1].id = 5;
  original[1].box = {100, 200, 100, 200};
  original[1].score = 0.0;
  original[1].mot_class = 7;
  original[1].visibility = 0.123456;
  original[2].frame = 9;
  original[2].id = 123456789012;
  original[2].box = {-10, -20, 10, 20};
  original[2].score = -1.0;
  std::ostringstream out;
  writeMotTracks(out, original);
  const std::vector<TrackedBox> read = readMotTracks(dir.write("gt.txt", out.str()));
  ASSERT_EQ(read.size(), original.size());
  for (std::size_t i = 0; i < original.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(read[i].frame, original[i].frame);
    EXPECT_EQ(read[i].id, original[i].id);
    expectBoxNear(read[i].box, original[i].box, 1e-3);
    EXPECT_NEAR(read[i].score, original[i].score, 1e-6);
    EXPECT_EQ(read[i].mot_class, original[i].mot_class);
    EXPECT_NEAR(read[i].visibility, original[i].visibility, 1e-6);
  }
}

std::vector<TrackReport> sampleReports() {
  std::vector<TrackReport> reports(2);
  reports[0].id = 7;
  reports[0].class_id = 1;
  reports[0].box = {10, 20, 40, 60};
  reports[0].score = 0.9f;
  reports[1].id = 18446744073709551615ull;  // ids are unsigned 64-bit
  reports[1].class_id = 0;
  reports[1].box = {1.234567, 2.5, 3.75, 4.125};
  reports[1].score = 0.123456f;
  return reports;
}

TEST(RoundTripTest, MotResultsExactFormat) {
  std::ostringstream out;
  writeMotResults(out, 3, sampleReports());
  EXPECT_EQ(out.str(),
            "3,7,10.000,20.000,30.000,40.000,0.9000,-1,-1,-1\n"
            "3,18446744073709551615,1.235,2.500,2.515,1.625,0.1235,-1,-1,-1\n");
  std::ostringstream none;
  writeMotResults(none, 3, {});
  EXPECT_EQ(none.str(), "");
}

TEST(RoundTripTest, MotResultsReadBack) {
  TempDir dir;
  std::vector<TrackReport> reports = sampleReports();
  reports[1].id = 8;
  std::ostringstream out;
  writeMotResults(out, 1, reports);
  writeMotResults(out, 2, {reports[0]});
  const std::vector<TrackedBox> read = readMotTracks(dir.write("results.txt", out.str()));
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].frame, 1);
  EXPECT_EQ(read[0].id, 7);
  expectBoxNear(read[0].box, reports[0].box, 1e-3);
  EXPECT_NEAR(read[0].score, 0.9, 1e-4);
  EXPECT_EQ(read[1].id, 8);
  expectBoxNear(read[1].box, reports[1].box, 1e-3);
  EXPECT_NEAR(read[1].score, 0.123456, 1e-4);
  EXPECT_EQ(read[2].frame, 2);
}

TEST(RoundTripTest, KittiDetections) {
  TempDir dir;
  const DetectionSequence original = sampleSequence(0);
  std::ostringstream out;
  writeKittiDetections(out, original, carPedestrian());
  const std::string path = dir.write("det.txt", out.str());
  const DetectionSequence read = readKittiDetections(path, carPedestrian());
  expectSequencesNear(read, original, 1e-6, 1e-6, /*compare_classes=*/true);
  EXPECT_EQ(out.str().substr(0, out.str().find('\n')),
            "0 -1 Pedestrian -1 -1 -10 10.250000 20.500000 110.125000 220.750000 -1 -1 -1 -1000 "
            "-1000 -1000 -10 0.987654");
}

TEST(RoundTripTest, KittiTracks) {
  TempDir dir;
  std::vector<TrackedBox> original(2);
  original[0].frame = 0;
  original[0].id = -1;
  original[0].type = "DontCare";
  original[0].truncated = -1;
  original[0].occluded = -1;
  original[0].box = {219.31, 188.49, 245.5, 218.56};
  original[1].frame = 12;
  original[1].id = 3;
  original[1].type = "Van";
  original[1].truncated = 2;
  original[1].occluded = 3;
  original[1].box = {1.0000004, 2, 3, 4};
  original[1].score = 23.539536;
  std::ostringstream out;
  writeKittiTracks(out, original);
  const std::vector<TrackedBox> read = readKittiTracks(dir.write("gt.txt", out.str()));
  ASSERT_EQ(read.size(), original.size());
  for (std::size_t i = 0; i < original.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(read[i].frame, original[i].frame);
    EXPECT_EQ(read[i].id, original[i].id);
    EXPECT_EQ(read[i].type, original[i].type);
    EXPECT_EQ(read[i].truncated, original[i].truncated);
    EXPECT_EQ(read[i].occluded, original[i].occluded);
    expectBoxNear(read[i].box, original[i].box, 1e-6);
    EXPECT_NEAR(read[i].score, original[i].score, 1e-6);
  }
  std::vector<TrackedBox> untyped(1);
  std::ostringstream ignored;
  EXPECT_THROW(writeKittiTracks(ignored, untyped), std::invalid_argument);
  untyped[0].type = "Traffic light";
  EXPECT_THROW(writeKittiTracks(ignored, untyped), std::invalid_argument);
}

TEST(RoundTripTest, KittiResults) {
  TempDir dir;
  std::ostringstream out;
  writeKittiResults(out, 4, sampleReports(), carPedestrian());
  const std::string text = out.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "4 7 Pedestrian -1 -1 -10 10.000000 20.000000 40.000000 60.000000 -1 -1 -1 -1000 "
            "-1000 -1000 -10 0.900000");
  std::vector<TrackReport> reports = sampleReports();
  reports[1].id = 99;
  std::ostringstream readable;
  writeKittiResults(readable, 4, reports, carPedestrian());
  const std::vector<TrackedBox> read = readKittiTracks(dir.write("results.txt", readable.str()));
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].frame, 4);
  EXPECT_EQ(read[0].id, 7);
  EXPECT_EQ(read[0].type, "Pedestrian");
  EXPECT_EQ(read[0].truncated, -1);
  EXPECT_EQ(read[1].type, "Car");
  EXPECT_EQ(read[1].id, 99);
  expectBoxNear(read[1].box, reports[1].box, 1e-6);
  EXPECT_NEAR(read[1].score, 0.123456, 1e-6);
}

TEST(RoundTripTest, Embeddings) {
  TempDir dir;
  DetectionSequence original = sampleSequence(1);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  for (Frame& frame : original.frames) {
    if (frame.number == 4 || frame.detections.empty()) continue;  // frame 4 stays IoU-only
    frame.embeddings.resize(static_cast<Eigen::Index>(frame.detections.size()), 16);
    for (Eigen::Index i = 0; i < frame.embeddings.size(); ++i) {
      frame.embeddings.data()[i] = value(random);
    }
  }
  std::ostringstream out;
  writeEmbeddings(out, original);
  DetectionSequence read = sampleSequence(1);
  readEmbeddings(dir.write("emb.csv", out.str()), read);
  for (std::size_t f = 0; f < original.frames.size(); ++f) {
    SCOPED_TRACE(f);
    const EmbeddingMatrix& expected = original.frames[f].embeddings;
    const EmbeddingMatrix& actual = read.frames[f].embeddings;
    ASSERT_EQ(actual.rows(), expected.rows());
    ASSERT_EQ(actual.cols(), expected.cols());
    for (Eigen::Index i = 0; i < expected.size(); ++i) {
      EXPECT_NEAR(actual.data()[i], expected.data()[i], 1e-6);
    }
  }
  EXPECT_FALSE(read.frames[3].hasEmbeddings());
}

}  // namespace
}  // namespace cort::io
