// cort_metrics' dataset layer on tiny files: TrackEval's KITTI and MOTChallenge preprocessing
// (what it removes, distractor classes, zero-marked rows), seqmaps, and errors naming file and line.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/io/sequence.hpp"
#include "cort/assignment/jonker_volgenant.hpp"
#include "cort/metrics/box_similarity.hpp"
#include "cort/metrics/clear.hpp"
#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/evaluation.hpp"
#include "cort/metrics/hota.hpp"
#include "cort/metrics/identity.hpp"
#include "cort/metrics/kitti_dataset.hpp"
#include "cort/metrics/mot_dataset.hpp"
#include "cort/metrics/numpy_sum.hpp"

namespace fs = std::filesystem;

namespace cort::metrics {
namespace {

class DatasetFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cort-metrics-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

// label_02 row: frame id type trunc occl alpha x1 y1 x2 y2 h w l x y z ry
std::string kittiRow(int frame, int id, const std::string& type, int trunc, int occl, double x1, double y1,
                     double x2, double y2) {
  return std::to_string(frame) + " " + std::to_string(id) + " " + type + " " + std::to_string(trunc) + " " +
         std::to_string(occl) + " -10 " + std::to_string(x1) + " " + std::to_string(y1) + " " +
         std::to_string(x2) + " " + std::to_string(y2) + " -1 -1 -1 -1000 -1000 -1000 -10\n";
}

TEST_F(DatasetFiles, KittiPreprocessingRemovesWhatTrackEvalRemoves) {
  std::string gt;
  gt += kittiRow(0, 1, "Car", 0, 0, 0, 0, 100, 100);          // kept
  gt += kittiRow(0, 2, "Van", 0, 0, 200, 0, 300, 100);        // distractor
  gt += kittiRow(0, 3, "Car", 1, 0, 400, 0, 500, 100);        // truncated: distractor
  gt += kittiRow(0, 4, "Car", 0, 0, 600, 0, 610, 10);         // small gt: kept (no gt height rule)
  gt += kittiRow(0, -1, "DontCare", -1, -1, 700, 0, 900, 200);
  gt += kittiRow(0, 5, "Pedestrian", 0, 3, 1000, 0, 1040, 100);  // occluded pedestrian
  std::string tracker;
  tracker += kittiRow(0, 10, "Car", -1, -1, 0, 0, 100, 100);      // TP with gt 1
  tracker += kittiRow(0, 11, "Car", -1, -1, 200, 0, 300, 100);    // on the van: removed
  tracker += kittiRow(0, 12, "Car", -1, -1, 400, 0, 500, 100);    // on truncated car: removed
  tracker += kittiRow(0, 13, "Car", -1, -1, 1200, 0, 1300, 20);   // unmatched, 20 px: removed
  tracker += kittiRow(0, 14, "Car", -1, -1, 750, 50, 850, 150);   // unmatched, inside DontCare
  tracker += kittiRow(0, 15, "Car", -1, -1, 1400, 0, 1500, 100);  // unmatched FP: kept
  tracker += kittiRow(0, -1, "Car", -1, -1, 1600, 0, 1700, 100);  // negative id: dropped
  tracker += kittiRow(0, 16, "Pedestrian", -1, -1, 1000, 0, 1040, 100);  // on occluded ped
  tracker += kittiRow(0, 17, "Cyclist", -1, -1, 0, 0, 100, 100);  // other class
  const KittiSequenceFiles files{"s", write("gt.txt", gt), write("tr.txt", tracker), 2};
  const KittiRawSequence raw = loadKittiSequence(files);
  ASSERT_EQ(raw.crowd_ignore_regions[0].size(), 1u);

  const EvalSequence car = preprocessKitti(raw, KittiClass::Car);
  EXPECT_EQ(car.num_gt_dets, 2);      // gt 1 and the small gt 4
  EXPECT_EQ(car.num_tracker_dets, 2);  // trackers 10 and 15
  EXPECT_EQ(car.numTimesteps(), 2);
  const MetricResults m = evaluateSequence(car);
  EXPECT_EQ(m.clear.clr_tp, 1);
  EXPECT_EQ(m.clear.clr_fp, 1);
  EXPECT_EQ(m.clear.clr_fn, 1);

  const EvalSequence ped = preprocessKitti(raw, KittiClass::Pedestrian);
  EXPECT_EQ(ped.num_gt_dets, 0);
  EXPECT_EQ(ped.num_tracker_dets, 0);
}

TEST_F(DatasetFiles, KittiPersonIsThePedestrianDistractor) {
  const std::string gt = kittiRow(0, 1, "Person", 0, 0, 0, 0, 50, 100);
  const std::string tracker = kittiRow(0, 1, "Pedestrian", -1, -1, 0, 0, 50, 100) +
                              kittiRow(0, 2, "Pedestrian", -1, -1, 300, 0, 350, 100);
  const KittiRawSequence raw = loadKittiSequence({"s", write("gt.txt", gt), write("tr.txt", tracker), 1});
  const EvalSequence ped = preprocessKitti(raw, KittiClass::Pedestrian);
  EXPECT_EQ(ped.num_gt_dets, 0);
  EXPECT_EQ(ped.num_tracker_dets, 1);  // the one on the sitting person is removed
}

TEST_F(DatasetFiles, KittiErrorsNameFileAndLine) {
  const std::string gt = "\n" + kittiRow(0, 1, "Car", 0, 0, 0, 0, 10, 10) + kittiRow(1, 2, "Bus", 0, 0, 0, 0, 10, 10);
  const std::string ok = kittiRow(0, 1, "Car", -1, -1, 0, 0, 10, 10);
  try {
    loadKittiSequence({"s", write("gt.txt", gt), write("tr.txt", ok), 5});
    FAIL() << "expected ParseError";
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.line(), 3u) << e.what();
    EXPECT_NE(std::string(e.what()).find("Bus"), std::string::npos) << e.what();
  }
  const std::string late = ok + kittiRow(7, 1, "Car", -1, -1, 0, 0, 10, 10);
  try {
    loadKittiSequence({"s", write("gt2.txt", ok), write("tr2.txt", late), 5});
    FAIL() << "expected ParseError";
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.line(), 2u) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the sequence"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadKittiSequence({"s", (dir_ / "missing.txt").string(), write("tr3.txt", ok), 5}), io::ParseError);
  // An id twice in one frame of the evaluated class (boxes tall enough to survive preprocessing).
  const std::string tall = kittiRow(0, 1, "Car", -1, -1, 0, 0, 50, 50);
  const KittiRawSequence raw =
      loadKittiSequence({"s", write("gt4.txt", tall), write("tr4.txt", tall + tall), 1});
  EXPECT_THROW(preprocessKitti(raw, KittiClass::Car), EvalError);
}

TEST_F(DatasetFiles, KittiSeqmap) {
  const auto entries = readKittiSeqmap(write("seqmap", "0000 empty 000000 000154\n\n0005 empty 000000 000297\n"));
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].name, "0000");
  EXPECT_EQ(entries[0].num_frames, 154);
  EXPECT_EQ(entries[1].num_frames, 297);
  EXPECT_THROW(readKittiSeqmap(write("bad", "0000 empty 000000\n")), io::ParseError);
  EXPECT_THROW(readKittiSeqmap(write("bad2", "0000 empty 0 x\n")), io::ParseError);
  EXPECT_THROW(readKittiSeqmap(write("dup", "0000 e 0 1\n0000 e 0 1\n")), io::ParseError);
}

TEST_F(DatasetFiles, MotZeroMarkedAndDistractors) {
  // MOT17 gt layout: frame,id,x,y,w,h,consider,class,visibility.
  const std::string gt =
      "1,1,0,0,10,10,1,1,1\n"      // pedestrian: kept
      "1,2,100,0,10,10,0,1,1\n"    // zero-marked: removed in both modes
      "1,3,200,0,10,10,1,7,1\n"    // static person: distractor
      "1,4,300,0,10,10,1,3,1\n";   // car: not evaluated
  const std::string tracker =
      "1,1,0,0,10,10,1,-1,-1,-1\n"
      "1,2,200,0,10,10,1,-1,-1,-1\n"   // on the static person
      "1,3,300,0,10,10,1,-1,-1,-1\n";  // on the car: stays (car is no distractor), an FP
  const MotSequenceFiles files{"s", write("gt.txt", gt), write("tr.txt", tracker), 2};
  const MotRawSequence raw = loadMotSequence(files);
  EXPECT_EQ(resolveMotBenchmark(raw, MotBenchmark::Auto), MotBenchmark::MOT17);

  const EvalSequence with = preprocessMot(raw, MotOptions{true, MotBenchmark::Auto});
  EXPECT_EQ(with.num_gt_dets, 1);
  EXPECT_EQ(with.num_tracker_dets, 2);
  const EvalSequence without = preprocessMot(raw, MotOptions{false, MotBenchmark::Auto});
  EXPECT_EQ(without.num_gt_dets, 1);  // zero-marked and non-pedestrian gt go either way
  EXPECT_EQ(without.num_tracker_dets, 3);
}

TEST_F(DatasetFiles, Mot15HasNoClassesAndNoPreprocessing) {
  const std::string gt = "1,1,0,0,10,10,1,-1,-1,-1\n2,1,0,0,10,10,1,-1,-1,-1\n";
  const std::string tracker = "1,5,0,0,10,10,1,-1,-1,-1\n2,5,1,0,10,10,1,-1,-1,-1\n";
  const MotRawSequence raw = loadMotSequence({"s", write("gt.txt", gt), write("tr.txt", tracker), 3});
  EXPECT_EQ(resolveMotBenchmark(raw, MotBenchmark::Auto), MotBenchmark::MOT15);
  const MetricResults m = evaluateSequence(preprocessMot(raw, MotOptions{}));
  EXPECT_EQ(m.clear.clr_tp, 2);
  EXPECT_EQ(m.clear.clr_frames, 3);
  EXPECT_NEAR(m.clear.motp_sum, 1.0 + 90.0 / 110.0, 1e-12);
}

TEST_F(DatasetFiles, MotErrors) {
  const std::string gt = "1,1,0,0,10,10,1,1,1\n";
  // A tracker class column above 1.
  try {
    loadMotSequence({"s", write("gt.txt", gt), write("tr.txt", "1,1,0,0,10,10,1,2\n"), 2});
    FAIL();
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(std::string(e.what()).find("pedestrian"), std::string::npos) << e.what();
  }
  // Frames beyond seqLength, duplicate ids (checked before preprocessing), bad rows.
  EXPECT_THROW(loadMotSequence({"s", write("gt2.txt", gt), write("tr2.txt", "3,1,0,0,10,10,1\n"), 2}), io::ParseError);
  EXPECT_THROW(loadMotSequence({"s", write("gt3.txt", gt + "1,1,5,5,10,10,0,3,1\n"), write("tr3.txt", ""), 2}),
               EvalError);
  EXPECT_THROW(loadMotSequence({"s", write("gt4.txt", gt), write("tr4.txt", "1,1,0,0,ten,10,1\n"), 2}),
               io::ParseError);
  const auto names = readMotSeqmap(write("seqmap.txt", "name\nMOT17-02\n\nMOT17-04\n"));
  EXPECT_EQ(names, (std::vector<std::string>{"MOT17-02", "MOT17-04"}));
}

}  // namespace
}  // namespace cort::metrics
