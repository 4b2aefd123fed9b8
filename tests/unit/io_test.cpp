// Tests of cort_io: every reader on small inline files (exact values and every error path), every
// writer through a round trip, and every reader on the real evaluation data when
// CORT_SHARED_DATA points at it.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cort/tracker/class_names.hpp"
#include "cort/io/formats.hpp"
#include "cort/io/sequence.hpp"

namespace cort::io {
namespace {

namespace fs = std::filesystem;

// ---- helpers ----------------------------------------------------------------------------------

// A fresh folder under the system temp dir per test, removed afterwards. The name mixes a random
// number, the clock and a counter so parallel test processes never share one.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    std::random_device random;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
      path_ = fs::temp_directory_path() / ("cort_io_test_" + std::to_string(random()) + "_" +
                                           std::to_string(stamp) + "_" + std::to_string(counter++));
      if (fs::create_directory(path_)) return;
    }
    throw std::runtime_error("cannot create a temporary directory");
  }
  ~TempDir() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path(const std::string& name) const { return (path_ / name).string(); }

  // Binary mode: the bytes, "\r\n" included, are exactly what the test wrote.
  std::string write(const std::string& name, const std::string& contents) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << contents;
    return file.string();
  }

 private:
  fs::path path_;
};

// Passes when `call` throws a ParseError that names `file`, points at `line` (":LINE:" in the
// message; 0 = the file as a whole) and contains `word`.
template <typename Call>
::testing::AssertionResult throwsParseError(Call&& call, const std::string& file, std::size_t line,
                                            const std::string& word) {
  try {
    call();
  } catch (const ParseError& error) {
    const std::string what = error.what();
    if (what.find(file) == std::string::npos) {
      return ::testing::AssertionFailure() << "message does not name " << file << ": " << what;
    }
    if (error.line() != line) {
      return ::testing::AssertionFailure()
             << "line " << error.line() << ", expected " << line << ": " << what;
    }
    const std::string located = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
    if (what.rfind(located, 0) != 0) {
      return ::testing::AssertionFailure()
             << "message does not start with '" << located << "': " << what;
    }
    if (what.find(word) == std::string::npos) {
      return ::testing::AssertionFailure() << "message lacks '" << word << "': " << what;
    }
    return ::testing::AssertionSuccess() << what;
  } catch (const std::exception& other) {
    return ::testing::AssertionFailure() << "threw something else: " << other.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

Detection makeDetection(ClassId class_id, float score, Box box) {
  Detection detection;
  detection.class_id = class_id;
  detection.score = score;
  detection.box = box;
  return detection;
}

void expectBoxNear(const Box& actual, const Box& expected, double tolerance) {
  EXPECT_NEAR(actual.x1, expected.x1, tolerance);
  EXPECT_NEAR(actual.y1, expected.y1, tolerance);
  EXPECT_NEAR(actual.x2, expected.x2, tolerance);
  EXPECT_NEAR(actual.y2, expected.y2, tolerance);
}

void expectSequencesNear(const DetectionSequence& actual, const DetectionSequence& expected,
                         double box_tolerance, double score_tolerance, bool compare_classes) {
  EXPECT_EQ(actual.first_frame, expected.first_frame);
  ASSERT_EQ(actual.frames.size(), expected.frames.size());
  for (std::size_t f = 0; f < expected.frames.size(); ++f) {
    SCOPED_TRACE("frame index " + std::to_string(f));
    EXPECT_EQ(actual.frames[f].number, expected.frames[f].number);
    ASSERT_EQ(actual.frames[f].detections.size(), expected.frames[f].detections.size());
    for (std::size_t d = 0; d < expected.frames[f].detections.size(); ++d) {
      const Detection& a = actual.frames[f].detections[d];
      const Detection& e = expected.frames[f].detections[d];
      expectBoxNear(a.box, e.box, box_tolerance);
      EXPECT_NEAR(a.score, e.score, score_tolerance);
      if (compare_classes) {
        EXPECT_EQ(a.class_id, e.class_id);
      }
    }
  }
}

const ClassNames& carPedestrian() {
  static const ClassNames classes({"Car", "Pedestrian"});
  return classes;
}

const ClassNames& pointRcnnClasses() {
  static const ClassNames classes({"Car", "Pedestrian", "Cyclist"});
  return classes;
}

// ---- ParseError -------------------------------------------------------------------------------

TEST(ParseErrorTest, WhatNamesFileAndLine) {
  const ParseError error("data/det.txt", 12, "bad row");
  EXPECT_STREQ(error.what(), "data/det.txt:12: bad row");
  EXPECT_EQ(error.file(), "data/det.txt");
  EXPECT_EQ(error.line(), 12u);
}

TEST(ParseErrorTest, WhatOmitsLineZero) {
  const ParseError error("data/det.txt", 0, "file not found");
  EXPECT_STREQ(error.what(), "data/det.txt: file not found");
  EXPECT_EQ(error.line(), 0u);
}

// ---- MOTChallenge detections ------------------------------------------------------------------

TEST(MotDetectionsTest, ParsesValuesFramesAndOrder) {
  TempDir dir;
  const std::string path = dir.write("det.txt",
                                     "1,-1,10,20,30,40,0.9,-1,-1,-1\n"
                                     "3,-1,1.5,2.5,3,4,0.25\n"
                                     "1,-1,0,0,0,0,1.5,-1,-1,-1\n");
  const DetectionSequence sequence = readMotDetections(path, 2);
  EXPECT_EQ(sequence.first_frame, 1);
  ASSERT_EQ(sequence.frames.size(), 3u);
  EXPECT_EQ(sequence.frames[0].number, 1);
  EXPECT_EQ(sequence.frames[1].number, 2);
  EXPECT_EQ(sequence.frames[2].number, 3);
  ASSERT_EQ(sequence.frames[0].detections.size(), 2u);
  EXPECT_TRUE(sequence.frames[1].detections.empty());
  ASSERT_EQ(sequence.frames[2].detections.size(), 1u);

  const Detection& first = sequence.frames[0].detections[0];
  EXPECT_EQ(first.class_id, 2);
  EXPECT_EQ(first.box, (Box{10, 20, 40, 60}));
  EXPECT_FLOAT_EQ(first.score, 0.9f);
  // Zero-size boxes are legal; confidences outside [0, 1] are kept as they are.
  EXPECT_EQ(sequence.frames[0].detections[1].box, (Box{0, 0, 0, 0}));
  EXPECT_FLOAT_EQ(sequence.frames[0].detections[1].score, 1.5f);
  EXPECT_EQ(sequence.frames[2].detections[0].box, (Box{1.5, 2.5, 4.5, 6.5}));
  EXPECT_FLOAT_EQ(sequence.frames[2].detections[0].score, 0.25f);
  EXPECT_TRUE(sequence.frames[0].embeddings.rows() == 0);
}

TEST(MotDetectionsTest, PadsToNumFrames) {
  TempDir dir;
  const std::string path = dir.write("det.txt", "2,-1,1,2,3,4,0.5\n");
  const DetectionSequence sequence = readMotDetections(path, 0, 5);
  ASSERT_EQ(sequence.frames.size(), 5u);
  EXPECT_EQ(sequence.frames.back().number, 5);
  EXPECT_EQ(sequence.frames[1].detections.size(), 1u);
}

TEST(MotDetectionsTest, EmptyFileGivesEmptyOrPaddedSequence) {
  TempDir dir;
  const std::string path = dir.write("det.txt", "");
  EXPECT_TRUE(readMotDetections(path, 0).frames.empty());
  EXPECT_EQ(readMotDetections(path, 0, 3).frames.size(), 3u);
}

TEST(MotDetectionsTest, AcceptsCrlfBlankLinesAndSurroundingWhitespace) {
  TempDir dir;
  const std::string path = dir.write("det.txt",
                                     "\xEF\xBB\xBF"
                                     "1,-1,10,20,30,40,0.9,-1,-1,-1\r\n"
                                     "\r\n"
                                     "   \r\n"
                                     "2, -1, 1, 2, 3, 4, 0.5  \t\r\n"
                                     "\n");
  const DetectionSequence sequence = readMotDetections(path, 0);
  ASSERT_EQ(sequence.frames.size(), 2u);
  EXPECT_EQ(sequence.frames[0].detections.size(), 1u);
  EXPECT_EQ(sequence.frames[1].detections[0].box, (Box{1, 2, 4, 6}));
}

TEST(MotDetectionsTest, CountsPhysicalLinesInCrlfFiles) {
  TempDir dir;
  const std::string path = dir.write("det.txt", "1,-1,1,2,3,4,0.5\r\n\r\n1,-1,1,2,3\r\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(path, 0); }, path, 3, "columns"));
}

TEST(MotDetectionsTest, MissingFile) {
  TempDir dir;
  const std::string path = dir.path("nope/det.txt");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(path, 0); }, path, 0, "not found"));
}

TEST(MotDetectionsTest, DirectoryInsteadOfFile) {
  TempDir dir;
  dir.write("folder/x.txt", "");
  const std::string path = dir.path("folder");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(path, 0); }, path, 0, "directory"));
}

TEST(MotDetectionsTest, WrongColumnCount) {
  TempDir dir;
  const std::string few = dir.write("few.txt", "1,-1,1,2,3,4,0.5\n1,-1,10,20,30,40\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(few, 0); }, few, 2, "found 6"));
  const std::string many = dir.write("many.txt", "1,-1,1,2,3,4,0.5,-1,-1,-1,7\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(many, 0); }, many, 1, "7 to 10"));
}

TEST(MotDetectionsTest, NonNumericField) {
  TempDir dir;
  const std::string path = dir.write("det.txt", "1,-1,12a,20,30,40,0.9\n");
  EXPECT_TRUE(
      throwsParseError([&] { readMotDetections(path, 0); }, path, 1, "'12a' is not a number"));
  const std::string frame = dir.write("frame.txt", "1.5,-1,12,20,30,40,0.9\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(frame, 0); }, frame, 1, "not an integer"));
  const std::string empty = dir.write("empty.txt", "1,-1,,20,30,40,0.9\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(empty, 0); }, empty, 1, "empty field"));
  const std::string world = dir.write("world.txt", "1,-1,1,20,30,40,0.9,-1,x,-1\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(world, 0); }, world, 1, "not a number"));
}

TEST(MotDetectionsTest, NonFiniteBoxOrScore) {
  TempDir dir;
  const std::string nan_box = dir.write("nan.txt", "1,-1,1,2,3,4,0.5\n2,-1,nan,20,30,40,0.9\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(nan_box, 0); }, nan_box, 2, "not finite"));
  const std::string inf_score = dir.write("inf.txt", "1,-1,1,2,3,4,inf\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(inf_score, 0); }, inf_score, 1, "conf"));
  const std::string huge = dir.write("huge.txt", "1,-1,1,2,3,4,1e300\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(huge, 0); }, huge, 1, "out of range"));
}

TEST(MotDetectionsTest, NegativeWidthOrHeight) {
  TempDir dir;
  const std::string width = dir.write("w.txt", "1,-1,10,20,-30,40,0.9\n");
  EXPECT_TRUE(
      throwsParseError([&] { readMotDetections(width, 0); }, width, 1, "negative box width"));
  const std::string height = dir.write("h.txt", "\n1,-1,10,20,30,-0.5,0.9\n");
  EXPECT_TRUE(
      throwsParseError([&] { readMotDetections(height, 0); }, height, 2, "negative box height"));
}

TEST(MotDetectionsTest, FrameOutOfRange) {
  TempDir dir;
  const std::string zero = dir.write("zero.txt", "0,-1,10,20,30,40,0.9\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(zero, 0); }, zero, 1, "1-based"));
  const std::string negative = dir.write("neg.txt", "-4,-1,10,20,30,40,0.9\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(negative, 0); }, negative, 1, "-4"));
  const std::string beyond = dir.write("beyond.txt", "1,-1,1,2,3,4,0.5\n6,-1,1,2,3,4,0.5\n");
  EXPECT_NO_THROW(readMotDetections(beyond, 0, 6));
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(beyond, 0, 5); }, beyond, 2, "beyond"));
  // Without num_frames a corrupt frame number must not allocate billions of frames.
  const std::string huge = dir.write("huge.txt", "4000000000,-1,1,2,3,4,0.5\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(huge, 0); }, huge, 1, "maximum"));
  const std::string overflow = dir.write("overflow.txt", "99999999999999999999,-1,1,2,3,4,0.5\n");
  EXPECT_TRUE(
      throwsParseError([&] { readMotDetections(overflow, 0); }, overflow, 1, "out of range"));
}

TEST(MotDetectionsTest, GarbageNeverCrashes) {
  TempDir dir;
  const std::string binary = dir.write("binary.txt", std::string("\0\x01\xff,,\n\n,", 8));
  EXPECT_THROW(readMotDetections(binary, 0), ParseError);
  const std::string commas = dir.write("commas.txt", ",,,,,,,,,\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(commas, 0); }, commas, 1, "empty field"));
}

// ---- MOTChallenge tracks (gt, results) --------------------------------------------------------

TEST(MotTracksTest, ReadsEveryLayout) {
  TempDir dir;
  const std::string path = dir.write("gt.txt",
                                     "1,7,10,20,30,40\n"                          // 6 columns
                                     "1,8,1,2,3,4,0\n"                            // 7
                                     "2,9,1,2,3,4,1,3\n"                          // 8
                                     "2,10,1,2,3,4,1,1,0.25\n"                    // 9: MOT16 gt
                                     "3,11,212,204,20,57,0,-3.1784,16.34,0.45\n"  // 10: MOT15 gt
                                     "3,12,5,6,0,0,-1,-1,-1,-1\n");               // results
  const std::vector<TrackedBox> rows = readMotTracks(path);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].frame, 1);
  EXPECT_EQ(rows[0].id, 7);
  EXPECT_EQ(rows[0].box, (Box{10, 20, 40, 60}));
  EXPECT_EQ(rows[0].score, 1.0);
  EXPECT_EQ(rows[0].mot_class, -1);
  EXPECT_EQ(rows[0].visibility, 1.0);
  EXPECT_TRUE(rows[0].type.empty());
  EXPECT_EQ(rows[1].score, 0.0);
  EXPECT_EQ(rows[2].mot_class, 3);
  EXPECT_EQ(rows[2].visibility, 1.0);
  EXPECT_EQ(rows[3].mot_class, 1);
  EXPECT_EQ(rows[3].visibility, 0.25);
  // MOT15 gt: columns 8..10 are world coordinates, not class and visibility.
  EXPECT_EQ(rows[4].mot_class, -1);
  EXPECT_EQ(rows[4].visibility, 1.0);
  EXPECT_EQ(rows[4].score, 0.0);
  EXPECT_EQ(rows[4].box, (Box{212, 204, 232, 261}));
  EXPECT_EQ(rows[5].score, -1.0);
  EXPECT_EQ(rows[5].box, (Box{5, 6, 5, 6}));
}

TEST(MotTracksTest, Errors) {
  TempDir dir;
  const std::string few = dir.write("few.txt", "1,2,3,4,5\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(few); }, few, 1, "6 to 10"));
  const std::string many = dir.write("many.txt", "1,1,1,1,1,1,1,1,1,1,1\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(many); }, many, 1, "found 11"));
  const std::string width = dir.write("w.txt", "1,1,1,1,1,1\n1,2,10,20,-1,40\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(width); }, width, 2, "negative box width"));
  const std::string nan = dir.write("nan.txt", "1,2,10,20,30,NaN\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(nan); }, nan, 1, "not finite"));
  const std::string frame = dir.write("frame.txt", "0,2,10,20,30,40\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(frame); }, frame, 1, "1-based"));
  const std::string id = dir.write("id.txt", "1,2x,10,20,30,40\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(id); }, id, 1, "'2x' is not an integer"));
  const std::string mot_class = dir.write("class.txt", "1,2,10,20,30,40,1,1.5,1\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(mot_class); }, mot_class, 1, "class"));
  const std::string missing = dir.path("missing.txt");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(missing); }, missing, 0, "not found"));
}

// ---- seqinfo.ini ------------------------------------------------------------------------------

TEST(SeqInfoTest, ReadsMotFile) {
  TempDir dir;
  const std::string path = dir.write("seqinfo.ini",
                                     "[Sequence]\r\nname=TUD-Campus\r\nimDir=img1\r\n"
                                     "frameRate=25\r\nseqLength=71\r\nimWidth=640\r\n"
                                     "imHeight=480\r\nimExt=.jpg\r\n\r\n");
  const SeqInfo info = readSeqInfo(path);
  EXPECT_EQ(info.name, "TUD-Campus");
  EXPECT_EQ(info.frame_rate, 25.0);
  EXPECT_EQ(info.length, 71);
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 480);
}

TEST(SeqInfoTest, Errors) {
  TempDir dir;
  const std::string no_length = dir.write("a.ini", "[Sequence]\nname=x\nframeRate=30\n");
  EXPECT_TRUE(throwsParseError([&] { readSeqInfo(no_length); }, no_length, 0, "seqLength"));
  const std::string bad_rate = dir.write("b.ini", "[Sequence]\nframeRate=fast\nseqLength=3\n");
  EXPECT_TRUE(throwsParseError([&] { readSeqInfo(bad_rate); }, bad_rate, 2, "'fast'"));
  const std::string bad_length = dir.write("c.ini", "[Sequence]\nseqLength=12a\n");
  EXPECT_TRUE(throwsParseError([&] { readSeqInfo(bad_length); }, bad_length, 2, "seqLength"));
  const std::string duplicate = dir.write("d.ini", "[Sequence]\nseqLength=1\nseqLength=2\n");
  EXPECT_TRUE(throwsParseError([&] { readSeqInfo(duplicate); }, duplicate, 3, "duplicate"));
  const std::string no_section = dir.write("e.ini", "seqLength=1\n");
  EXPECT_TRUE(throwsParseError([&] { readSeqInfo(no_section); }, no_section, 0, "[Sequence]"));
  const std::string junk = dir.write("f.ini", "[Sequence]\nseqLength=1\njunk\n");
  EXPECT_TRUE(throwsParseError([&] { readSeqInfo(junk); }, junk, 3, "key=value"));
  const std::string missing = dir.path("missing.ini");
  EXPECT_TRUE(throwsParseError([&] { readSeqInfo(missing); }, missing, 0, "not found"));
}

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
