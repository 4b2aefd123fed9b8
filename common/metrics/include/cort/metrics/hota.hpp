#pragma once
// HOTA (Luiten et al., "HOTA: A Higher Order Metric for Evaluating Multi-Object Tracking",
// IJCV 2020), computed as TrackEval's trackeval/metrics/hota.py computes it: at each of the 19
// localisation thresholds alpha = 0.05, 0.10, ..., 0.95 (np.arange(0.05, 0.99, 0.05)), with one
// Hungarian matching per frame on the "global alignment score" times the similarity.

#include <array>
#include <vector>

#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/field.hpp"

namespace cort::metrics {

inline constexpr int kNumHotaAlphas = 19;
using AlphaArray = std::array<double, kNumHotaAlphas>;

// np.arange(0.05, 0.99, 0.05): numpy fills start + i * (second - start), so these are exactly
// 0.05 + i * 0.05 in double arithmetic (0.15000000000000002, ...), not the decimal values.
const AlphaArray& hotaAlphas();

// np.mean of an alpha array: the figure TrackEval's summary reports for an array field.
double alphaMean(const AlphaArray& values);

// Every field of HOTA.fields; scores are fractions in [0, 1] (TrackEval prints 100x).
struct HotaResult {
  // Per alpha (TrackEval's float_array_fields).
  AlphaArray hota{};   // HOTA  = sqrt(DetA * AssA)
  AlphaArray det_a{};  // DetA  = TP / (TP + FN + FP)
  AlphaArray ass_a{};  // AssA
  AlphaArray det_re{}; // DetRe = TP / (TP + FN)
  AlphaArray det_pr{}; // DetPr = TP / (TP + FP)
  AlphaArray ass_re{}; // AssRe
  AlphaArray ass_pr{}; // AssPr
  AlphaArray loc_a{};  // LocA: mean similarity of the TPs
  AlphaArray owta{};   // OWTA  = sqrt(DetRe * AssA)
  // Per alpha counts (integer_array_fields; float arrays in TrackEval too).
  AlphaArray tp{};  // HOTA_TP
  AlphaArray fn{};  // HOTA_FN
  AlphaArray fp{};  // HOTA_FP
  // float_fields
  double hota_0 = 0.0;        // HOTA(0): HOTA at the lowest alpha
  double loc_a_0 = 0.0;       // LocA(0)
  double hota_loc_a_0 = 0.0;  // HOTALocA(0) = HOTA(0) * LocA(0)

  // {"HOTA", hota}, {"DetA", det_a}, ... in TrackEval's order (float arrays, then counts).
  std::vector<std::pair<const char*, const AlphaArray*>> arrayFields() const;
  // HOTA(0), LocA(0), HOTALocA(0).
  std::vector<NamedValue> scalarFields() const;
};

// HOTA.eval_sequence.
HotaResult computeHota(const EvalSequence& sequence);

// HOTA.combine_sequences: counts summed, AssA/AssRe/AssPr averaged weighted by HOTA_TP, LocA
// weighted by HOTA_TP, the rest recomputed.
HotaResult combineHotaSequences(const std::vector<HotaResult>& per_sequence);

// HOTA.combine_classes_class_averaged: counts summed, every score the plain mean over classes.
// TrackEval's default keeps empty classes (ignore_empty_classes=False); with true, classes with
// TP + FN + FP == 0 at every alpha are left out (NaN scores if all are).
HotaResult combineHotaClassesClassAveraged(const std::vector<HotaResult>& per_class,
                                           bool ignore_empty_classes = false);

// HOTA.combine_classes_det_averaged: the same as combining sequences.
HotaResult combineHotaClassesDetAveraged(const std::vector<HotaResult>& per_class);

}  // namespace cort::metrics
