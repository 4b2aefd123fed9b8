// Reproduces every figure of metrics-reference/expected.json, TrackEval's scores of the CIWT
// tracker on KITTI (val split and all 21 training sequences, car and pedestrian, Kitti2DBox
// preprocessing) and of a tracker on MOT15 TUD-Campus / TUD-Stadtmitte (MotChallenge2DBox,
// DO_PREPROC=False): scores within 0.01 points, counts exactly.
//
// The data comes from CORT_SHARED_DATA (set by CMake to ../shared/data); without it the tests
// skip and say what is missing.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/io/formats.hpp"
#include "cort/metrics/evaluation.hpp"
#include "cort/metrics/kitti_dataset.hpp"
#include "cort/metrics/mot_dataset.hpp"

namespace fs = std::filesystem;

namespace cort::metrics {
namespace {

constexpr double kScoreTolerance = 0.01;  // points (percent)

class MetricsReference : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* root = std::getenv("CORT_SHARED_DATA");
    if (!root) {
      GTEST_SKIP() << "CORT_SHARED_DATA is not set; point it at the shared data folder holding "
                      "metrics-reference/, kitti/ and mot15/";
    }
    data_ = root;
    expected_file_ = data_ / "metrics-reference" / "expected.json";
    if (!fs::is_regular_file(expected_file_) || !fs::is_directory(data_ / "kitti" / "label_02") ||
        !fs::is_directory(data_ / "mot15")) {
      GTEST_SKIP() << "reference data not found under CORT_SHARED_DATA=" << data_
                   << " (needs metrics-reference/expected.json, kitti/label_02, mot15)";
    }
    std::ifstream in(expected_file_);
    expected_ = nlohmann::json::parse(in);
  }

  // Compares every figure of `expected` (one result block: {"HOTA": .., "IDSW": .., ...}) with
  // `actual`, printing a line per figure.
  void compare(const std::string& label, const nlohmann::json& expected, const MetricResults& actual) {
    struct Figure {
      std::function<double(const MetricResults&)> value;
      bool is_count;
    };
    static const std::map<std::string, Figure> kFigures = {
        {"HOTA", {[](const MetricResults& m) { return 100 * alphaMean(m.hota.hota); }, false}},
        {"DetA", {[](const MetricResults& m) { return 100 * alphaMean(m.hota.det_a); }, false}},
        {"AssA", {[](const MetricResults& m) { return 100 * alphaMean(m.hota.ass_a); }, false}},
        {"LocA", {[](const MetricResults& m) { return 100 * alphaMean(m.hota.loc_a); }, false}},
        {"MOTA", {[](const MetricResults& m) { return 100 * m.clear.mota; }, false}},
        {"MOTP", {[](const MetricResults& m) { return 100 * m.clear.motp; }, false}},
        {"IDF1", {[](const MetricResults& m) { return 100 * m.identity.idf1; }, false}},
        {"IDSW", {[](const MetricResults& m) { return m.clear.idsw; }, true}},
        {"FP", {[](const MetricResults& m) { return m.clear.clr_fp; }, true}},
        {"FN", {[](const MetricResults& m) { return m.clear.clr_fn; }, true}},
        {"MT", {[](const MetricResults& m) { return m.clear.mt; }, true}},
        {"ML", {[](const MetricResults& m) { return m.clear.ml; }, true}},
        {"Frag", {[](const MetricResults& m) { return m.clear.frag; }, true}},
    };
    ASSERT_TRUE(expected.is_object()) << label;
    for (const auto& [field, value] : expected.items()) {
      const auto it = kFigures.find(field);
      ASSERT_NE(it, kFigures.end()) << label << ": expected.json has a figure '" << field
                                    << "' this test does not know";
      ASSERT_TRUE(value.is_number()) << label << " " << field;
      const double want = value.get<double>();
      const double got = it->second.value(actual);
      std::printf("  %-44s %-5s expected %9.3f  cort %9.3f\n", label.c_str(), field.c_str(), want, got);
      if (it->second.is_count) {
        EXPECT_EQ(got, want) << label << " " << field;
      } else {
        EXPECT_NEAR(got, want, kScoreTolerance) << label << " " << field;
      }
      ++compared_;
    }
  }

  static std::size_t countFigures(const nlohmann::json& block) {
    std::size_t n = 0;
    for (const auto& [key, value] : block.items()) {
      if (value.is_number()) ++n;
      if (value.is_object()) n += countFigures(value);
    }
    return n;
  }

  std::vector<KittiSequenceFiles> kittiSplit(const std::string& split) const {
    const fs::path kitti = data_ / "kitti";
    std::vector<KittiSequenceFiles> out;
    for (const SeqmapEntry& e : readKittiSeqmap((kitti / ("evaluate_tracking.seqmap." + split)).string())) {
      out.push_back({e.name, (kitti / "label_02" / (e.name + ".txt")).string(),
                     (data_ / "metrics-reference" / "kitti-ciwt" / (e.name + ".txt")).string(), e.num_frames});
    }
    return out;
  }

  fs::path data_;
  fs::path expected_file_;
  nlohmann::json expected_;
  std::size_t compared_ = 0;
};

TEST_F(MetricsReference, MotChallengeTudSequencesWithoutPreprocessing) {
  const nlohmann::json& block = expected_.at("motchallenge");
  std::vector<MotSequenceFiles> sequences;
  for (const auto& [name, figures] : block.items()) {
    if (!figures.is_object()) continue;  // "format"
    const fs::path seq = data_ / "mot15" / name;
    sequences.push_back({name, (seq / "gt" / "gt.txt").string(),
                         (data_ / "metrics-reference" / "motchallenge" / name / "test.txt").string(),
                         io::readSeqInfo((seq / "seqinfo.ini").string()).length});
  }
  ASSERT_EQ(sequences.size(), 2u);
  const EvaluationResults results = evaluateMot(sequences, MotOptions{/*do_preproc=*/false, MotBenchmark::Auto});
  ASSERT_EQ(results.classes.size(), 1u);
  for (const SequenceResults& s : results.classes[0].sequences) {
    compare("MOT15 " + s.sequence, block.at(s.sequence), s.metrics);
  }
  EXPECT_EQ(compared_, countFigures(block));
}

TEST_F(MetricsReference, KittiCiwtValAndTrainingSplits) {
  const nlohmann::json& block = expected_.at("kitti");
  for (const auto& [split_label, classes] : block.items()) {
    if (!classes.is_object()) continue;  // "format"
    std::string split;
    if (split_label.rfind("val split", 0) == 0) split = "val";
    if (split_label.rfind("all 21 training", 0) == 0) split = "training";
    ASSERT_FALSE(split.empty()) << "expected.json has a KITTI block '" << split_label << "' this test does not know";
    const std::vector<KittiSequenceFiles> sequences = kittiSplit(split);
    const auto start = std::chrono::steady_clock::now();
    const EvaluationResults results = evaluateKitti(sequences, {KittiClass::Car, KittiClass::Pedestrian});
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // A wall-clock figure, printed rather than asserted (machines differ).
    std::printf("KITTI %s: scored %zu sequences (car, pedestrian: load, preprocess, all metrics) in %.1f ms\n",
                split.c_str(), sequences.size(), ms);
    for (const ClassResults& cls : results.classes) {
      compare("KITTI " + split + " " + cls.class_name, classes.at(cls.class_name), cls.combined);
    }
  }
  EXPECT_EQ(compared_, countFigures(block));
}

// The per-sequence work runs on several threads; the figures must not depend on how many.
TEST_F(MetricsReference, KittiResultsDoNotDependOnThreadCount) {
  const std::vector<KittiSequenceFiles> sequences = kittiSplit("val");
  const EvaluationResults one = evaluateKitti(sequences, {KittiClass::Car, KittiClass::Pedestrian}, 1);
  const EvaluationResults two = evaluateKitti(sequences, {KittiClass::Car, KittiClass::Pedestrian}, 2);
  for (std::size_t c = 0; c < one.classes.size(); ++c) {
    const MetricResults& a = one.classes[c].combined;
    const MetricResults& b = two.classes[c].combined;
    for (int i = 0; i < kNumHotaAlphas; ++i) EXPECT_EQ(a.hota.hota[i], b.hota.hota[i]);
    EXPECT_EQ(a.clear.mota, b.clear.mota);
    EXPECT_EQ(a.clear.motp_sum, b.clear.motp_sum);
    EXPECT_EQ(a.identity.idf1, b.identity.idf1);
  }
}

}  // namespace
}  // namespace cort::metrics
