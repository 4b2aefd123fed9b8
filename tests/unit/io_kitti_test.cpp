// Tests of cort_io's KITTI tracking and PointRCNN readers on small inline files: exact values
// and every error path.

#include "unit/io_test_support.hpp"

namespace cort::io {
namespace {

using namespace cort::io::testing;

// ---- KITTI detections -------------------------------------------------------------------------

TEST(KittiDetectionsTest, ParsesValuesSkipsDontCare) {
  TempDir dir;
  const std::string path = dir.write(
      "det.txt",
      "0 -1 Car 0 0 -1.79 296.74 161.75 455.22 292.37 2.0 1.82 4.43 -4.55 1.85 13.41 -2.11 0.75\n"
      "0 -1 DontCare -1 -1 -10 219.31 188.49 245.50 218.56 -1000 -1000 -1000 -10 -1 -1 -1\n"
      "0\t-1  pedestrian 0 0 -1 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10\n"
      "3 -1 dontcare -1 -1 -10 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10\n"
      "2 -1 Car 1 2 -1 5 6 5 6 -1 -1 -1 -1000 -1000 -1000 -10 2.5   \n");
  const DetectionSequence sequence = readKittiDetections(path, carPedestrian());
  EXPECT_EQ(sequence.first_frame, 0);
  ASSERT_EQ(sequence.frames.size(), 4u);  // frame 3 holds only DontCare but exists
  ASSERT_EQ(sequence.frames[0].detections.size(), 2u);
  const Detection& car = sequence.frames[0].detections[0];
  EXPECT_EQ(car.class_id, 0);
  EXPECT_EQ(car.box, (Box{296.74, 161.75, 455.22, 292.37}));
  EXPECT_FLOAT_EQ(car.score, 0.75f);
  const Detection& pedestrian = sequence.frames[0].detections[1];
  EXPECT_EQ(pedestrian.class_id, 1);  // case-insensitive class lookup
  EXPECT_FLOAT_EQ(pedestrian.score, 1.0f);
  EXPECT_TRUE(sequence.frames[1].detections.empty());
  ASSERT_EQ(sequence.frames[2].detections.size(), 1u);
  EXPECT_FLOAT_EQ(sequence.frames[2].detections[0].score, 2.5f);  // any finite score is kept
  EXPECT_TRUE(sequence.frames[3].detections.empty());
  EXPECT_EQ(readKittiDetections(path, carPedestrian(), 10).frames.size(), 10u);
}

TEST(KittiDetectionsTest, UnknownClassListsKnownOnes) {
  TempDir dir;
  const std::string path = dir.write("det.txt",
                                     "0 -1 Car 0 0 -1 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10\n"
                                     "1 -1 Tram 0 0 -1 1 2 3 4 -1 -1 -1 -1000 -1000 -1000 -10\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(path, carPedestrian()); }, path, 2,
                               "unknown class 'Tram' (known: Car, Pedestrian)"));
}

TEST(KittiDetectionsTest, Errors) {
  TempDir dir;
  const std::string tail = " -1 -1 -1 -1000 -1000 -1000 -10";
  const std::string inverted_x = dir.write("x.txt", "0 -1 Car 0 0 -1 10 2 5 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(inverted_x, carPedestrian()); },
                               inverted_x, 1, "negative box width"));
  const std::string inverted_y = dir.write("y.txt", "\n\n0 -1 Car 0 0 -1 1 20 5 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(inverted_y, carPedestrian()); },
                               inverted_y, 3, "negative box height"));
  const std::string nan = dir.write("nan.txt", "0 -1 Car 0 0 -1 1 2 nan 4" + tail + "\n");
  EXPECT_TRUE(
      throwsParseError([&] { readKittiDetections(nan, carPedestrian()); }, nan, 1, "not finite"));
  // Finite but beyond the tracker's box rule (cort/geometry/box_check.hpp): refused at its line.
  const std::string huge = dir.write("huge.txt", "0 -1 Car 0 0 -1 1 2 3 4" + tail + "\n1 -1 Car 0 0 -1 1 2 1e200 4" +
                                                     tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(huge, carPedestrian()); }, huge, 2,
                               "column 9 (x2): '1e200' is outside [-1e+09, 1e+09] (box coordinates)"));
  const std::string short_row = dir.write("short.txt", "0 -1 Car 0 0 -1 1 2 3 4 -1 -1 -1\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(short_row, carPedestrian()); }, short_row,
                               1, "17 or 18 space-separated columns, found 13"));
  const std::string long_row = dir.write("long.txt", "0 -1 Car 0 0 -1 1 2 3 4" + tail + " 1 1\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(long_row, carPedestrian()); }, long_row, 1,
                               "found 19"));
  const std::string garbage = dir.write("garbage.txt", "0 -1 Car 0 0 -1 1 2 3 4a" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(garbage, carPedestrian()); }, garbage, 1,
                               "'4a' is not a number"));
  const std::string ignored = dir.write("ignored.txt",
                                        "0 -1 Car 0 0 -1 1 2 3 4 -1 -1 -1 -1000 "
                                        "-1000 -1000 -10x\n");
  EXPECT_TRUE(
      throwsParseError([&] { readKittiDetections(ignored, carPedestrian()); }, ignored, 1, "ry"));
  const std::string score = dir.write("score.txt", "0 -1 Car 0 0 -1 1 2 3 4" + tail + " nan\n");
  EXPECT_TRUE(
      throwsParseError([&] { readKittiDetections(score, carPedestrian()); }, score, 1, "score"));
  const std::string negative = dir.write("neg.txt", "-1 -1 Car 0 0 -1 1 2 3 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(negative, carPedestrian()); }, negative, 1,
                               "negative"));
  const std::string beyond = dir.write("beyond.txt", "0 -1 Car 0 0 -1 1 2 3 4" + tail + "\n" +
                                                         "5 -1 Car 0 0 -1 1 2 3 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(beyond, carPedestrian(), 5); }, beyond, 2,
                               "beyond"));
  const std::string missing = dir.path("missing.txt");
  EXPECT_TRUE(throwsParseError([&] { readKittiDetections(missing, carPedestrian()); }, missing, 0,
                               "not found"));
}

// ---- KITTI tracks (gt, results) ---------------------------------------------------------------

TEST(KittiTracksTest, ReadsGroundTruthAndResults) {
  TempDir dir;
  const std::string path = dir.write(
      "tracks.txt",
      "0 -1 DontCare -1 -1 -10.000000 219.310000 188.490000 245.500000 218.560000 -1000.000000 "
      "-1000.000000 -1000.000000 -10.000000 -1.000000 -1.000000 -1.000000\r\n"
      "0 0 Van 1 2 -1.793451 296.744956 161.752147 455.226042 292.372804 2.000000 1.823255 "
      "4.433886 -4.552284 1.858523 13.410495 -2.115488\r\n"
      "3 0 Pedestrian -1.000000 -1 -5.046892 797.704352 162.866932 888.064807 330.081735 "
      "1.409559 0.667334 0.902490 2.179429 1.470824 6.178360 -10.000000 0.481789 \r\n"
      // CIWT 0006 line 643: x1 > x2 after clipping x2 to the image; kept, see formats.hpp.
      "232 13 Car 1.9 -1 -4.747240 1251.147552 157.338055 1242.000000 176.843742 1.452365 "
      "1.659722 4.031461 46.566518 0.485219 54.415065 -10.000000 6.844660\r\n");
  const std::vector<TrackedBox> rows = readKittiTracks(path);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].frame, 0);
  EXPECT_EQ(rows[0].id, -1);
  EXPECT_EQ(rows[0].type, "DontCare");
  EXPECT_EQ(rows[0].truncated, -1);
  EXPECT_EQ(rows[0].occluded, -1);
  EXPECT_EQ(rows[0].score, 1.0);
  EXPECT_EQ(rows[1].type, "Van");
  EXPECT_EQ(rows[1].truncated, 1);
  EXPECT_EQ(rows[1].occluded, 2);
  EXPECT_EQ(rows[1].box, (Box{296.744956, 161.752147, 455.226042, 292.372804}));
  EXPECT_EQ(rows[2].frame, 3);
  EXPECT_EQ(rows[2].truncated, -1);  // "-1.000000"
  EXPECT_EQ(rows[2].score, 0.481789);
  EXPECT_EQ(rows[3].truncated, 1);  // int(float("1.9")), as the KITTI devkit reads it
  EXPECT_EQ(rows[3].score, 6.844660);
  EXPECT_FALSE(rows[3].box.isValid());
  EXPECT_EQ(rows[3].mot_class, -1);
}

TEST(KittiTracksTest, Errors) {
  TempDir dir;
  const std::string tail = " -1 -1 -1 -1000 -1000 -1000 -10";
  const std::string nan = dir.write("nan.txt", "0 1 Car 0 0 -1 inf 2 3 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiTracks(nan); }, nan, 1, "not finite"));
  const std::string huge = dir.write("huge.txt", "0 1 Car 0 0 -1 -2e9 2 3 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiTracks(huge); }, huge, 1, "'-2e9' is outside [-1e+09, 1e+09]"));
  const std::string negative = dir.write("neg.txt", "-2 1 Car 0 0 -1 1 2 3 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiTracks(negative); }, negative, 1, "negative"));
  const std::string columns = dir.write("cols.txt", "0 1 Car 0 0 -1 1 2 3 4\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiTracks(columns); }, columns, 1, "columns"));
  const std::string id = dir.write("id.txt", "0 1.5 Car 0 0 -1 1 2 3 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiTracks(id); }, id, 1, "not an integer"));
  const std::string level = dir.write("level.txt", "0 1 Car x 0 -1 1 2 3 4" + tail + "\n");
  EXPECT_TRUE(throwsParseError([&] { readKittiTracks(level); }, level, 1, "truncated"));
}

// ---- PointRCNN --------------------------------------------------------------------------------

TEST(PointRcnnTest, ScoreIsLogistic) {
  EXPECT_EQ(pointRcnnScore(0.0), 0.5f);
  EXPECT_NEAR(pointRcnnScore(2.0), 1.0 / (1.0 + std::exp(-2.0)), 1e-7);
  EXPECT_NEAR(pointRcnnScore(-2.0), 1.0 / (1.0 + std::exp(2.0)), 1e-7);
  float previous = pointRcnnScore(-60.0);
  for (double logit = -60.0; logit <= 60.0; logit += 0.01) {
    const float score = pointRcnnScore(logit);
    ASSERT_GE(score, previous) << logit;
    ASSERT_GE(score, 0.0f);
    ASSERT_LE(score, 1.0f);
    if (std::fabs(logit) < 8.0 && logit > -60.0) {
      ASSERT_GT(score, previous) << "strictly increasing at " << logit;
    }
    previous = score;
  }
  EXPECT_EQ(pointRcnnScore(-1e6), 0.0f);
  EXPECT_EQ(pointRcnnScore(1e6), 1.0f);
}

TEST(PointRcnnTest, ReadsClassFilesInTypeOrder) {
  TempDir dir;
  dir.write("Car/0001.txt",
            "0,2,298.3125,165.1800,458.2292,293.4391,8.2981,1.9605,1.8137,4.7549,-4.5720,1.8435,"
            "13.5308,-2.1125,-1.7867\n"
            "2,2,1,2,3,4,0,1,1,1,1,1,1,1,1\n"
            "0,2,10,20,30,40,-1.5,1,1,1,1,1,1,1\n");  // 7 3D fields also accepted
  dir.write("Pedestrian/0001.txt", "0,1,5,6,7,8,1.0,1,1,1,1,1,1,1,1\r\n\r\n");
  dir.write("Other/0001.txt", "this is not read\n");
  const DetectionSequence sequence =
      readPointRcnnSequence(dir.path(""), "0001", pointRcnnClasses());
  EXPECT_EQ(sequence.name, "0001");
  EXPECT_EQ(sequence.first_frame, 0);
  ASSERT_EQ(sequence.frames.size(), 3u);
  const std::vector<Detection>& frame0 = sequence.frames[0].detections;
  ASSERT_EQ(frame0.size(), 3u);
  EXPECT_EQ(frame0[0].class_id, 1);  // Pedestrian first
  EXPECT_EQ(frame0[0].box, (Box{5, 6, 7, 8}));
  EXPECT_FLOAT_EQ(frame0[0].score, pointRcnnScore(1.0));
  EXPECT_EQ(frame0[1].class_id, 0);  // then Car, in file order
  EXPECT_EQ(frame0[1].box, (Box{298.3125, 165.1800, 458.2292, 293.4391}));
  EXPECT_FLOAT_EQ(frame0[1].score, pointRcnnScore(8.2981));
  EXPECT_EQ(frame0[2].box, (Box{10, 20, 30, 40}));
  EXPECT_TRUE(sequence.frames[1].detections.empty());
  ASSERT_EQ(sequence.frames[2].detections.size(), 1u);
  EXPECT_FLOAT_EQ(sequence.frames[2].detections[0].score, 0.5f);
  EXPECT_EQ(readPointRcnnSequence(dir.path(""), "0001", pointRcnnClasses(), 7).frames.size(), 7u);
}

TEST(PointRcnnTest, Errors) {
  TempDir dir;
  const std::string car = dir.write("Car/0001.txt",
                                    "0,2,1,2,3,4,0,1,1,1,1,1,1,1,1\n"
                                    "1,1,1,2,3,4,0,1,1,1,1,1,1,1,1\n");
  const std::string root = dir.path("");
  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0001", pointRcnnClasses()); },
                               car, 2, "does not match the folder Car"));

  const std::string pedestrian =
      dir.write("Pedestrian/0002.txt", "0,1,1,2,3,4,0,1,1,1,1,1,1,1,1\n");
  const ClassNames cars_only({"Car"});
  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0002", cars_only); }, pedestrian,
                               1, "unknown class 'Pedestrian' (known: Car)"));

  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0042", pointRcnnClasses()); },
                               root, 0, "sequence '0042'"));
  const std::string missing_root = dir.path("nowhere");
  EXPECT_TRUE(
      throwsParseError([&] { readPointRcnnSequence(missing_root, "0001", pointRcnnClasses()); },
                       missing_root, 0, "not found"));

  const std::string columns = dir.write("Cyclist/0003.txt", "0,3,1,2,3,4,0\n");
  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0003", pointRcnnClasses()); },
                               columns, 1, "14 or 15 comma-separated columns, found 7"));
  const std::string beyond = dir.write("Cyclist/0004.txt", "9,3,1,2,3,4,0,1,1,1,1,1,1,1,1\n");
  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0004", pointRcnnClasses(), 9); },
                               beyond, 1, "beyond"));
  const std::string inverted = dir.write("Cyclist/0005.txt", "0,3,5,2,3,4,0,1,1,1,1,1,1,1,1\n");
  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0005", pointRcnnClasses()); },
                               inverted, 1, "negative box width"));
  const std::string far = dir.write("Cyclist/0007.txt", "0,3,1,2,3e9,4,0,1,1,1,1,1,1,1,1\n");
  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0007", pointRcnnClasses()); }, far, 1,
                               "'3e9' is outside [-1e+09, 1e+09]"));
  const std::string logit = dir.write("Cyclist/0006.txt", "0,3,1,2,3,4,nan,1,1,1,1,1,1,1,1\n");
  EXPECT_TRUE(throwsParseError([&] { readPointRcnnSequence(root, "0006", pointRcnnClasses()); },
                               logit, 1, "not finite"));
}

TEST(PointRcnnTest, ListsSequences) {
  TempDir dir;
  dir.write("Car/0003.txt", "");
  dir.write("Car/0001.txt", "");
  dir.write("Cyclist/0002.txt", "");
  dir.write("Cyclist/0001.txt", "");
  dir.write("Cyclist/notes.md", "");
  dir.write("Trucks/0009.txt", "");
  EXPECT_EQ(listPointRcnnSequences(dir.path("")),
            (std::vector<std::string>{"0001", "0002", "0003"}));
  const std::string missing = dir.path("nowhere");
  EXPECT_TRUE(throwsParseError([&] { listPointRcnnSequences(missing); }, missing, 0, "not found"));
  const std::string empty_root = dir.path("Trucks");
  EXPECT_TRUE(
      throwsParseError([&] { listPointRcnnSequences(empty_root); }, empty_root, 0, "PointRCNN"));
}

}  // namespace
}  // namespace cort::io
