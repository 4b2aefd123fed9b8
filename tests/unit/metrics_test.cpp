// cort_metrics on hand-made cases whose HOTA, CLEAR and Identity values are worked out by hand
// from TrackEval's definitions, plus properties on random sequences (count identities, bounds,
// symmetry, invariance to id labels, the per-component Identity solution against TrackEval's one
// big matrix). The KITTI / MOTChallenge preprocessing is in metrics_dataset_test.cpp.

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

constexpr double kTol = 1e-12;

// A frame given as file ids and a dense similarity matrix (rows gt, cols tracker).
struct Frame {
  std::vector<std::int64_t> gt;
  std::vector<std::int64_t> tracker;
  std::vector<std::vector<double>> similarity;
};

EvalSequence makeSequence(const std::vector<Frame>& frames) {
  std::vector<FileIdFrame> out;
  for (const Frame& f : frames) {
    FileIdFrame ff;
    ff.gt_ids = f.gt;
    ff.tracker_ids = f.tracker;
    ff.similarity.resize(static_cast<Eigen::Index>(f.gt.size()), static_cast<Eigen::Index>(f.tracker.size()));
    for (std::size_t i = 0; i < f.gt.size(); ++i) {
      for (std::size_t j = 0; j < f.tracker.size(); ++j) {
        ff.similarity(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = f.similarity.at(i).at(j);
      }
    }
    out.push_back(std::move(ff));
  }
  return relabelIds("test", std::move(out), 0);
}

void expectAllAlphas(const AlphaArray& values, double expected, const char* what) {
  for (int a = 0; a < kNumHotaAlphas; ++a) EXPECT_NEAR(values[a], expected, kTol) << what << " at alpha " << a;
}

// ---- numpy-compatible sums and the alpha grid ---------------------------------------------------

TEST(NumpySum, ShortRunsAreLeftToRight) {
  const std::vector<double> v = {1e16, 1.0, -1e16, 1.0};
  // ((1e16 + 1) - 1e16) + 1 = 0 + 1 in doubles, as numpy's loop gives.
  EXPECT_EQ(numpyPairwiseSum(v.data(), v.size()), ((1e16 + 1.0) - 1e16) + 1.0);
}

TEST(NumpySum, EightOrMoreUseInterleavedPartialSums) {
  std::vector<double> v(16, 0.0);
  v[0] = 1e16;
  v[1] = 1.0;
  v[8] = -1e16;
  // r0 = 1e16 + (-1e16) = 0 and r1 = 1 are combined last: 1, where left to right loses the 1.
  EXPECT_EQ(numpyPairwiseSum(v.data(), v.size()), 1.0);
  // With 10 values v[8] is in the left-to-right tail instead: (1e16 + 1) - 1e16 = 0.
  std::vector<double> w(v.begin(), v.begin() + 10);
  EXPECT_EQ(numpyPairwiseSum(w.data(), w.size()), 0.0);
}

TEST(NumpySum, StridedAndLongRunsSumExactIntegers) {
  std::vector<double> v(1000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i);
  EXPECT_EQ(numpyPairwiseSum(v.data(), v.size()), 999.0 * 1000.0 / 2.0);
  EXPECT_EQ(numpyPairwiseSum(v.data(), 500, 2), 2.0 * 499.0 * 500.0 / 2.0);
  EXPECT_TRUE(std::isnan(numpyMean(nullptr, 0)));
}

TEST(HotaAlphas, AreNumpysArange) {
  const AlphaArray& a = hotaAlphas();
  EXPECT_EQ(a.size(), 19u);
  EXPECT_EQ(a[0], 0.05);
  for (int i = 0; i < kNumHotaAlphas; ++i) EXPECT_EQ(a[i], 0.05 + i * 0.05);
  EXPECT_NEAR(a[18], 0.95, 1e-15);
}

// ---- box similarity ----------------------------------------------------------------------------

TEST(BoxSimilarity, IouOfSimpleBoxes) {
  EXPECT_DOUBLE_EQ(boxIou(Box{0, 0, 10, 10}, Box{0, 0, 10, 10}), 1.0);
  EXPECT_DOUBLE_EQ(boxIou(Box{0, 0, 10, 10}, Box{20, 20, 30, 30}), 0.0);
  EXPECT_DOUBLE_EQ(boxIou(Box{0, 0, 10, 10}, Box{5, 0, 15, 10}), 50.0 / 150.0);
}

TEST(BoxSimilarity, DegenerateBoxesScoreZeroLikeTrackEval) {
  // An inverted box (x1 < x0, as CIWT writes after clipping) has a negative area: IoU 0 even
  // with a box it overlaps by its corners, and IoA 0.
  const Box inverted{1251.1, 150, 1242, 200};
  EXPECT_EQ(boxIou(inverted, Box{1200, 150, 1260, 200}), 0.0);
  EXPECT_EQ(boxIoa(inverted, Box{1200, 150, 1260, 200}), 0.0);
  // Zero-area boxes.
  EXPECT_EQ(boxIou(Box{5, 5, 5, 10}, Box{0, 0, 10, 10}), 0.0);
  EXPECT_EQ(boxIou(Box{5, 5, 5, 10}, Box{5, 5, 5, 10}), 0.0);
}

TEST(BoxSimilarity, IoaIsOverTheFirstBoxArea) {
  EXPECT_DOUBLE_EQ(boxIoa(Box{0, 0, 10, 10}, Box{5, 0, 100, 100}), 0.5);
  EXPECT_DOUBLE_EQ(boxIoa(Box{5, 0, 100, 100}, Box{0, 0, 10, 10}), 50.0 / (95.0 * 100.0));
  const Eigen::MatrixXd m = boxIoa({Box{0, 0, 10, 10}}, {Box{0, 0, 5, 10}, Box{50, 50, 60, 60}});
  ASSERT_EQ(m.rows(), 1);
  ASSERT_EQ(m.cols(), 2);
  EXPECT_DOUBLE_EQ(m(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(m(0, 1), 0.0);
}

// ---- hand-computed sequences -------------------------------------------------------------------

TEST(Metrics, PerfectTrackingScoresOne) {
  std::vector<Frame> frames;
  for (int t = 0; t < 5; ++t) frames.push_back({{1, 2}, {7, 9}, {{1.0, 0.0}, {0.0, 1.0}}});
  const MetricResults m = evaluateSequence(makeSequence(frames));
  expectAllAlphas(m.hota.hota, 1.0, "HOTA");
  expectAllAlphas(m.hota.det_a, 1.0, "DetA");
  expectAllAlphas(m.hota.ass_a, 1.0, "AssA");
  expectAllAlphas(m.hota.loc_a, 1.0, "LocA");
  expectAllAlphas(m.hota.tp, 10.0, "HOTA_TP");
  EXPECT_DOUBLE_EQ(m.hota.hota_0, 1.0);
  EXPECT_DOUBLE_EQ(m.clear.mota, 1.0);
  EXPECT_DOUBLE_EQ(m.clear.motp, 1.0);
  EXPECT_EQ(m.clear.idsw, 0);
  EXPECT_EQ(m.clear.mt, 2);
  EXPECT_EQ(m.clear.frag, 0);
  EXPECT_EQ(m.clear.clr_frames, 5);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 1.0);
  EXPECT_EQ(m.identity.idtp, 10);
  EXPECT_EQ(m.count.gt_ids, 2);
  EXPECT_EQ(m.count.dets, 10);
}

// One gt over four frames, tracked by id 0 then id 1 (IoU 1 throughout).
TEST(Metrics, OneIdSwitch) {
  const std::vector<Frame> frames = {
      {{5}, {0}, {{1.0}}}, {{5}, {0}, {{1.0}}}, {{5}, {1}, {{1.0}}}, {{5}, {1}, {{1.0}}}};
  const MetricResults m = evaluateSequence(makeSequence(frames));
  // CLEAR: 4 TP, 1 IDSW: MOTA = (4 - 0 - 1) / 4.
  EXPECT_EQ(m.clear.clr_tp, 4);
  EXPECT_EQ(m.clear.idsw, 1);
  EXPECT_DOUBLE_EQ(m.clear.mota, 0.75);
  EXPECT_DOUBLE_EQ(m.clear.moda, 1.0);
  EXPECT_EQ(m.clear.frag, 0);  // tracked in every frame: one track start
  // Identity: gt 5 can keep only one tracker id: IDTP 2, IDFN 2, IDFP 2, IDF1 = 2 / (2 + 2).
  EXPECT_EQ(m.identity.idtp, 2);
  EXPECT_EQ(m.identity.idfn, 2);
  EXPECT_EQ(m.identity.idfp, 2);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.5);
  // HOTA: every pair (5, 0) and (5, 1) has 2 matches, |gt| = 4, |tracker| = 2:
  // A = 2 / (4 + 2 - 2) = 0.5, AssRe = 2 / 4, AssPr = 2 / 2; DetA = 1; HOTA = sqrt(0.5).
  expectAllAlphas(m.hota.det_a, 1.0, "DetA");
  expectAllAlphas(m.hota.ass_a, 0.5, "AssA");
  expectAllAlphas(m.hota.ass_re, 0.5, "AssRe");
  expectAllAlphas(m.hota.ass_pr, 1.0, "AssPr");
  expectAllAlphas(m.hota.hota, std::sqrt(0.5), "HOTA");
}

TEST(Metrics, AllFalsePositivesWithoutGt) {
  const std::vector<Frame> frames = {{{}, {3, 4}, {}}, {{}, {3}, {}}};
  const MetricResults m = evaluateSequence(makeSequence(frames));
  expectAllAlphas(m.hota.fp, 3.0, "HOTA_FP");
  expectAllAlphas(m.hota.hota, 0.0, "HOTA");
  expectAllAlphas(m.hota.loc_a, 1.0, "LocA");  // TrackEval's early return sets LocA to 1
  EXPECT_EQ(m.clear.clr_fp, 3);
  EXPECT_DOUBLE_EQ(m.clear.mota, 0.0);  // early return: MOTA left at 0, not -inf
  EXPECT_DOUBLE_EQ(m.clear.mlr, 1.0);
  EXPECT_EQ(m.clear.clr_frames, 0);
  EXPECT_EQ(m.identity.idfp, 3);
  EXPECT_DOUBLE_EQ(m.identity.idf1, 0.0);
}

TEST(Metrics, EmptyTrackerGivesOnlyMisses) {
  const std::vector<Frame> frames = {{{1, 2}, {}, {{}, {}}}, {{1}, {}, {{}}}};
  const MetricResults m = evaluateSequence(makeSequence(frames));
  expectAllAlphas(m.hota.fn, 3.0, "HOTA_FN");
  expectAllAlphas(m.hota.tp, 0.0, "HOTA_TP");
  EXPECT_EQ(m.clear.clr_fn, 3);
  EXPECT_EQ(m.clear.ml, 2);
  EXPECT_DOUBLE_EQ(m.clear.mlr, 1.0);
  EXPECT_EQ(m.identity.idfn, 3);
  EXPECT_EQ(m.identity.idtp, 0);
}

TEST(Metrics, EmptySequenceIsAllZero) {
  const MetricResults m = evaluateSequence(makeSequence({{{}, {}, {}}, {{}, {}, {}}}));
  expectAllAlphas(m.hota.hota, 0.0, "HOTA");
  EXPECT_EQ(m.clear.clr_tp + m.clear.clr_fn + m.clear.clr_fp, 0);
  EXPECT_EQ(m.identity.idtp + m.identity.idfn + m.identity.idfp, 0);
}

// gt and tracker both present every frame but never overlapping: everything is FP and FN.
TEST(Metrics, NoOverlapIsAllFalsePositivesAndMisses) {
  const std::vector<Frame> frames(3, Frame{{1}, {1}, {{0.0}}});
  const MetricResults m = evaluateSequence(makeSequence(frames));
  EXPECT_EQ(m.clear.clr_fp, 3);
  EXPECT_EQ(m.clear.clr_fn, 3);
  EXPECT_DOUBLE_EQ(m.clear.mota, -1.0);  // (0 - 3 - 0) / 3
  EXPECT_EQ(m.clear.ml, 1);
  expectAllAlphas(m.hota.det_a, 0.0, "DetA");
  // LocA = max(1e-10, 0) / max(1e-10, 0) = 1.
  expectAllAlphas(m.hota.loc_a, 1.0, "LocA");
  EXPECT_EQ(m.identity.idfn, 3);
  EXPECT_EQ(m.identity.idfp, 3);
}

TEST(Clear, IdSwitchCountsAcrossAGapInTheGt) {
  // gt 1 is matched to tracker 0, absent from frame 1, then matched to tracker 1: an IDSW
  // (prev_tracker_id remembers any number of frames back) and a new track start (Frag).
  const std::vector<Frame> frames = {
      {{1}, {0}, {{0.9}}}, {{}, {0}, {}}, {{1}, {1}, {{0.9}}}};
  const ClearResult c = computeClear(makeSequence(frames));
  EXPECT_EQ(c.idsw, 1);
  EXPECT_EQ(c.clr_tp, 2);
  EXPECT_EQ(c.clr_fp, 1);
}

TEST(Clear, FragCountsTrackRestarts) {
  // Matched, missed (tracker box elsewhere), matched: two track starts, Frag 1.
  const std::vector<Frame> frames = {
      {{1}, {0}, {{0.8}}}, {{1}, {0}, {{0.1}}}, {{1}, {0}, {{0.8}}}, {{1}, {0}, {{0.8}}}};
  const ClearResult c = computeClear(makeSequence(frames));
  EXPECT_EQ(c.frag, 1);
  EXPECT_EQ(c.idsw, 0);
  EXPECT_EQ(c.clr_tp, 3);
  EXPECT_EQ(c.mt, 0);  // 3 / 4 = 0.75 is not > 0.8
  EXPECT_EQ(c.pt, 1);
  EXPECT_DOUBLE_EQ(c.motp, 0.8);
}

TEST(Clear, FrameWithoutTrackerDetsDoesNotBreakTheTrack) {
  // TrackEval skips such a frame before updating prev_timestep_tracker_id, so the track is
  // still "previously tracked" afterwards: no new start, no Frag.
  const std::vector<Frame> frames = {{{1}, {0}, {{0.8}}}, {{1}, {}, {{}}}, {{1}, {0}, {{0.8}}}};
  const ClearResult c = computeClear(makeSequence(frames));
  EXPECT_EQ(c.frag, 0);
  EXPECT_EQ(c.clr_fn, 1);
}

TEST(Clear, ContinuingTheTrackBeatsHigherSimilarity) {
  // Frame 1 offers tracker 2 at IoU 0.9, but tracker 1 (0.6) continues the previous match.
  const std::vector<Frame> frames = {{{1}, {1}, {{0.7}}}, {{1}, {1, 2}, {{0.6, 0.9}}}};
  const ClearResult c = computeClear(makeSequence(frames));
  EXPECT_EQ(c.idsw, 0);
  EXPECT_EQ(c.clr_fp, 1);
  EXPECT_DOUBLE_EQ(c.motp_sum, 0.7 + 0.6);
}

TEST(Clear, ThresholdIsInclusiveWithinEps) {
  EXPECT_EQ(computeClear(makeSequence({{{1}, {1}, {{0.5}}}})).clr_tp, 1);
  EXPECT_EQ(computeClear(makeSequence({{{1}, {1}, {{0.5 - 1e-9}}}})).clr_tp, 0);
}

TEST(Clear, MostlyTrackedNeedsMoreThanEightyPercent) {
  std::vector<Frame> frames(5, Frame{{1}, {1}, {{0.9}}});
  frames[4].similarity = {{0.1}};
  const ClearResult four_of_five = computeClear(makeSequence(frames));
  EXPECT_EQ(four_of_five.mt, 0);  // 0.8 is not > 0.8
  EXPECT_EQ(four_of_five.pt, 1);
  frames.assign(5, Frame{{1}, {1}, {{0.1}}});
  frames[0].similarity = {{0.9}};
  const ClearResult one_of_five = computeClear(makeSequence(frames));
  EXPECT_EQ(one_of_five.pt, 1);  // 0.2 >= 0.2
  EXPECT_EQ(one_of_five.ml, 0);
}

TEST(Hota, MatchesCountOnlyAtAlphasUpToTheirSimilarity) {
  const HotaResult h = computeHota(makeSequence({{{1}, {1}, {{0.5}}}}));
  for (int a = 0; a < kNumHotaAlphas; ++a) {
    const bool passes = hotaAlphas()[a] <= 0.5 + 1e-12;
    EXPECT_EQ(h.tp[a], passes ? 1.0 : 0.0) << "alpha " << hotaAlphas()[a];
    EXPECT_EQ(h.fn[a], passes ? 0.0 : 1.0);
    EXPECT_NEAR(h.loc_a[a], passes ? 0.5 : 1.0, kTol);
  }
  EXPECT_EQ(h.tp[9], 1.0);   // alpha 0.5 itself: similarity >= alpha - eps
  EXPECT_EQ(h.tp[10], 0.0);  // alpha 0.55
}

TEST(Hota, MatchingPrefersTheGloballyAlignedTrack) {
  // Frames 0-2: gt 1 overlaps tracker 1 only. Frame 3: it overlaps tracker 1 (0.6) and tracker
  // 2 (0.7) equally placed otherwise; tracker 1's global alignment wins despite lower IoU.
  const std::vector<Frame> frames = {{{1}, {1}, {{0.9}}},
                                     {{1}, {1}, {{0.9}}},
                                     {{1}, {1}, {{0.9}}},
                                     {{1}, {1, 2}, {{0.6, 0.7}}}};
  const HotaResult h = computeHota(makeSequence(frames));
  // At alpha 0.05 all 4 gt dets are TP with tracker 1: LocA = (0.9 * 3 + 0.6) / 4.
  EXPECT_NEAR(h.loc_a[0], (0.9 * 3 + 0.6) / 4.0, kTol);
  EXPECT_EQ(h.fp[0], 1.0);
  // AssA at alpha 0.05: pair (1, 1): 4 matches, |gt| 4, |tr 1| 4: A = 1.
  EXPECT_NEAR(h.ass_a[0], 1.0, kTol);
}

TEST(Identity, PicksTheAssignmentMinimisingErrors) {
  // gt 1: 3 frames with tracker 1, 1 frame with tracker 2; gt 2: 2 frames with tracker 2.
  const std::vector<Frame> frames = {{{1}, {1}, {{0.9}}},
                                     {{1}, {1}, {{0.9}}},
                                     {{1}, {1}, {{0.9}}},
                                     {{1, 2}, {2}, {{0.9}, {0.0}}},
                                     {{2}, {2}, {{0.9}}}};
  const IdentityResult r = computeIdentity(makeSequence(frames));
  // Best: 1-1 (3 frames) and 2-2 (1 frame): IDTP 4 of 6 gt dets and of 5 tracker dets
  // (tracker 1: 3, tracker 2: 2), so IDFN 2, IDFP 1, IDF1 = 4 / (4 + 0.5 + 1).
  EXPECT_EQ(r.idtp, 4);
  EXPECT_EQ(r.idfn, 2);
  EXPECT_EQ(r.idfp, 1);
  EXPECT_DOUBLE_EQ(r.idf1, 4.0 / 5.5);
}

// ---- combining ----------------------------------------------------------------------------------

TEST(Combine, SequencesSumCountsAndRecomputeScores) {
  const MetricResults a = evaluateSequence(makeSequence(std::vector<Frame>(4, Frame{{1}, {1}, {{1.0}}})));
  const MetricResults b = evaluateSequence(makeSequence({{{1}, {1}, {{0.0}}}, {{1}, {}, {{}}}}));
  const MetricResults c = combineSequences({a, b});
  EXPECT_EQ(c.clear.clr_tp, 4);
  EXPECT_EQ(c.clear.clr_fn, 2);
  EXPECT_EQ(c.clear.clr_fp, 1);
  EXPECT_DOUBLE_EQ(c.clear.mota, (4.0 - 1.0) / 6.0);
  EXPECT_EQ(c.identity.idtp, 4);
  EXPECT_DOUBLE_EQ(c.identity.idr, 4.0 / 6.0);
  EXPECT_EQ(c.hota.tp[0], 4.0);
  // AssA weighted by HOTA_TP: b has no TP, so the combined AssA is a's, 1.
  EXPECT_NEAR(c.hota.ass_a[0], 1.0, kTol);
  EXPECT_NEAR(c.hota.det_a[0], 4.0 / 7.0, kTol);
  EXPECT_EQ(c.count.gt_dets, 6);
}

TEST(Combine, ClassAveragedHotaKeepsEmptyClassesClearDoesNot) {
  const MetricResults full = evaluateSequence(makeSequence(std::vector<Frame>(3, Frame{{1}, {1}, {{1.0}}})));
  const MetricResults empty = evaluateSequence(makeSequence({{{}, {}, {}}}));
  const MetricResults av = combineClassesClassAveraged({full, empty});
  EXPECT_NEAR(av.hota.hota[0], 0.5, kTol);  // mean of 1 and 0 (ignore_empty_classes=False)
  EXPECT_DOUBLE_EQ(av.clear.mota, 1.0);     // the empty class is left out
  EXPECT_DOUBLE_EQ(av.identity.idf1, 1.0);
  const MetricResults det = combineClassesDetAveraged({full, empty});
  EXPECT_NEAR(det.hota.hota[0], 1.0, kTol);
  EXPECT_DOUBLE_EQ(det.clear.mota, 1.0);
  // With only empty classes the class averages are NaN, as np.mean([]).
  EXPECT_TRUE(std::isnan(combineClassesClassAveraged({empty}).clear.mota));
}

// ---- relabelling and id checks -------------------------------------------------------------------

TEST(EvalSequence, IdsAreRelabelledInIncreasingOrder) {
  const EvalSequence s = makeSequence({{{42, 7}, {100}, {{0.5}, {0.1}}}, {{7}, {-3, 100}, {{0.0, 0.2}}}});
  EXPECT_EQ(s.num_gt_ids, 2);
  EXPECT_EQ(s.num_tracker_ids, 2);
  EXPECT_EQ(s.frames[0].gt_ids, (std::vector<int>{1, 0}));
  EXPECT_EQ(s.frames[1].tracker_ids, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.num_gt_dets, 3);
  EXPECT_EQ(s.num_tracker_dets, 3);
}

TEST(EvalSequence, DuplicateIdInAFrameIsAnError) {
  try {
    makeSequence({{{1}, {5, 5}, {{0.5, 0.5}}}});
    FAIL() << "expected EvalError";
  } catch (const EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("same ID more than once"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("5"), std::string::npos);
  }
  EXPECT_THROW(makeSequence({{{2, 2}, {}, {{}, {}}}}), EvalError);
}

// ---- properties on random sequences --------------------------------------------------------------

EvalSequence randomSequence(std::mt19937& rng, int num_frames, int max_gt, int max_tracker) {
  std::uniform_int_distribution<int> count_gt(0, max_gt), count_tracker(0, max_tracker);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Frame> frames;
  for (int t = 0; t < num_frames; ++t) {
    Frame f;
    const int ng = count_gt(rng), nt = count_tracker(rng);
    std::vector<std::int64_t> gt_pool(10), tracker_pool(14);
    for (std::size_t i = 0; i < gt_pool.size(); ++i) gt_pool[i] = static_cast<std::int64_t>(i);
    for (std::size_t i = 0; i < tracker_pool.size(); ++i) tracker_pool[i] = static_cast<std::int64_t>(100 + i);
    std::shuffle(gt_pool.begin(), gt_pool.end(), rng);
    std::shuffle(tracker_pool.begin(), tracker_pool.end(), rng);
    f.gt.assign(gt_pool.begin(), gt_pool.begin() + ng);
    f.tracker.assign(tracker_pool.begin(), tracker_pool.begin() + nt);
    f.similarity.assign(static_cast<std::size_t>(ng), std::vector<double>(static_cast<std::size_t>(nt), 0.0));
    for (auto& row : f.similarity) {
      for (double& s : row) s = unit(rng) < 0.4 ? unit(rng) : 0.0;
    }
    frames.push_back(std::move(f));
  }
  return makeSequence(frames);
}

EvalSequence transposed(const EvalSequence& s) {
  EvalSequence out = s;
  std::swap(out.num_gt_ids, out.num_tracker_ids);
  std::swap(out.num_gt_dets, out.num_tracker_dets);
  for (EvalFrame& f : out.frames) {
    std::swap(f.gt_ids, f.tracker_ids);
    f.similarity.transposeInPlace();
  }
  return out;
}

// TrackEval's Identity exactly: one (G + T) x (G + T) matrix for the whole sequence.
IdentityResult identityWithOneBigMatrix(const EvalSequence& seq) {
  IdentityResult res;
  const int G = seq.num_gt_ids, T = seq.num_tracker_ids;
  if (seq.num_tracker_dets == 0) {
    res.idfn = static_cast<double>(seq.num_gt_dets);
    return res;
  }
  if (seq.num_gt_dets == 0) {
    res.idfp = static_cast<double>(seq.num_tracker_dets);
    return res;
  }
  Eigen::MatrixXd potential = Eigen::MatrixXd::Zero(G, T);
  Eigen::VectorXd gt_count = Eigen::VectorXd::Zero(G), tracker_count = Eigen::VectorXd::Zero(T);
  for (const EvalFrame& f : seq.frames) {
    for (std::size_t i = 0; i < f.gt_ids.size(); ++i) {
      for (std::size_t j = 0; j < f.tracker_ids.size(); ++j) {
        if (f.similarity(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) >= 0.5) {
          potential(f.gt_ids[i], f.tracker_ids[j]) += 1;
        }
      }
    }
    for (const int g : f.gt_ids) gt_count(g) += 1;
    for (const int t : f.tracker_ids) tracker_count(t) += 1;
  }
  CostMatrix fn = CostMatrix::Zero(G + T, G + T), fp = CostMatrix::Zero(G + T, G + T);
  fp.block(G, 0, T, T).setConstant(1e10);
  fn.block(0, T, G, G).setConstant(1e10);
  for (int g = 0; g < G; ++g) {
    fn.block(g, 0, 1, T).setConstant(gt_count(g));
    fn(g, T + g) = gt_count(g);
  }
  for (int t = 0; t < T; ++t) {
    fp.block(0, t, G, 1).setConstant(tracker_count(t));
    fp(t + G, t) = tracker_count(t);
  }
  fn.block(0, 0, G, T) -= potential;
  fp.block(0, 0, G, T) -= potential;
  JonkerVolgenantAssignment solver;
  const CostMatrix cost = fn + fp;
  for (const auto& [r, c] : solver.solve(cost, std::numeric_limits<double>::infinity()).matches) {
    res.idfn += fn(r, c);
    res.idfp += fp(r, c);
  }
  res.idtp = gt_count.sum() - res.idfn;
  return res;
}

TEST(MetricProperties, CountsAddUpAndScoresAreBounded) {
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 200; ++trial) {
    const EvalSequence s = randomSequence(rng, 12, 5, 6);
    const MetricResults m = evaluateSequence(s);
    const double gt = static_cast<double>(s.num_gt_dets), tr = static_cast<double>(s.num_tracker_dets);
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      EXPECT_EQ(m.hota.tp[a] + m.hota.fn[a], gt);
      EXPECT_EQ(m.hota.tp[a] + m.hota.fp[a], tr);
      if (a > 0) {
        EXPECT_LE(m.hota.tp[a], m.hota.tp[a - 1]);
      }
      for (const double v : {m.hota.hota[a], m.hota.det_a[a], m.hota.ass_a[a], m.hota.det_re[a],
                             m.hota.det_pr[a], m.hota.ass_re[a], m.hota.ass_pr[a], m.hota.loc_a[a]}) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0 + 1e-12);
      }
      EXPECT_LE(m.hota.det_a[a], std::min(m.hota.det_re[a], m.hota.det_pr[a]) + 1e-12);
      EXPECT_LE(m.hota.ass_a[a], std::min(m.hota.ass_re[a], m.hota.ass_pr[a]) + 1e-12);
    }
    if (s.num_gt_dets > 0 && s.num_tracker_dets > 0) {
      EXPECT_EQ(m.clear.clr_tp + m.clear.clr_fn, gt);
      EXPECT_EQ(m.clear.clr_tp + m.clear.clr_fp, tr);
      EXPECT_EQ(m.clear.mt + m.clear.pt + m.clear.ml, s.num_gt_ids);
      EXPECT_LE(m.clear.mota, 1.0);
    }
    EXPECT_EQ(m.identity.idtp + m.identity.idfn, gt);
    EXPECT_EQ(m.identity.idtp + m.identity.idfp, tr);
    // IDTP can never exceed the CLEAR TPs plus... at least it cannot exceed the 0.5-overlaps.
    EXPECT_GE(m.identity.idf1, 0.0);
    EXPECT_LE(m.identity.idf1, 1.0);
  }
}

TEST(MetricProperties, IdentityPerComponentEqualsTrackEvalsWholeMatrix) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 300; ++trial) {
    const EvalSequence s = randomSequence(rng, 10, 6, 7);
    const IdentityResult fast = computeIdentity(s);
    const IdentityResult reference = identityWithOneBigMatrix(s);
    EXPECT_EQ(fast.idtp, reference.idtp) << "trial " << trial;
    EXPECT_EQ(fast.idfn, reference.idfn) << "trial " << trial;
    EXPECT_EQ(fast.idfp, reference.idfp) << "trial " << trial;
  }
}

TEST(MetricProperties, SwappingGtAndTrackerSwapsRecallAndPrecision) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const EvalSequence s = randomSequence(rng, 10, 4, 4);
    const MetricResults m = evaluateSequence(s);
    const MetricResults t = evaluateSequence(transposed(s));
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      EXPECT_NEAR(m.hota.hota[a], t.hota.hota[a], 1e-9);
      EXPECT_NEAR(m.hota.det_re[a], t.hota.det_pr[a], 1e-9);
      EXPECT_NEAR(m.hota.ass_re[a], t.hota.ass_pr[a], 1e-9);
    }
    EXPECT_EQ(m.identity.idtp, t.identity.idtp);
    EXPECT_EQ(m.identity.idfn, t.identity.idfp);
  }
}

TEST(MetricProperties, IdLabelsDoNotMatter) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    EvalSequence s = randomSequence(rng, 10, 4, 5);
    const MetricResults before = evaluateSequence(s);
    // Reverse the tracker ids' labels.
    for (EvalFrame& f : s.frames) {
      for (int& id : f.tracker_ids) id = s.num_tracker_ids - 1 - id;
    }
    const MetricResults after = evaluateSequence(s);
    for (int a = 0; a < kNumHotaAlphas; ++a) EXPECT_NEAR(before.hota.hota[a], after.hota.hota[a], 1e-12);
    EXPECT_EQ(before.clear.idsw, after.clear.idsw);
    EXPECT_EQ(before.clear.clr_tp, after.clear.clr_tp);
    EXPECT_EQ(before.identity.idtp, after.identity.idtp);
  }
}

}  // namespace
}  // namespace cort::metrics
