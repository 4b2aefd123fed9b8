// Tests of cort_io's MOTChallenge readers (det, gt/results, seqinfo.ini) and of ParseError, on
// small inline files: exact values and every error path.

#include "unit/io_test_support.hpp"

namespace cort::io {
namespace {

using namespace cort::io::testing;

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
  // Finite boxes beyond the tracker's rule (cort/geometry/box_check.hpp), at their line: a corner,
  // and a far corner x + w that only the sum puts out of range.
  const std::string far = dir.write("far.txt", "1,-1,1,2,3,4,0.5\n2,-1,1e200,2,3,4,0.5\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(far, 0); }, far, 2,
                               "column 3 (x): '1e200' is outside [-1e+09, 1e+09] (box coordinates)"));
  const std::string wide = dir.write("wide.txt", "1,-1,9e8,2,3e8,4,0.5\n");
  EXPECT_TRUE(throwsParseError([&] { readMotDetections(wide, 0); }, wide, 1,
                               "column 5 (w): x + w is 1.2e+09, outside [-1e+09, 1e+09]"));
  const std::string gt = dir.write("gt.txt", "1,1,1,2,3,1e10,1,1,1\n");
  EXPECT_TRUE(throwsParseError([&] { readMotTracks(gt); }, gt, 1, "y + h is 1e+10, outside [-1e+09, 1e+09]"));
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

}  // namespace
}  // namespace cort::io
