#pragma once
// The CLEAR MOT metrics (Bernardin & Stiefelhagen 2008) as TrackEval's
// trackeval/metrics/clear.py computes them: a per-frame Hungarian matching at similarity
// >= 0.5 that first keeps each gt with the tracker id it had in the previous frame, then
// maximises total similarity; MOTA, MOTP, IDSW, MT/PT/ML (ratios > 0.8 / >= 0.2) and Frag.

#include <cstdint>
#include <vector>

#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/field.hpp"

namespace cort::metrics {

// Every field of CLEAR.fields; scores are fractions (TrackEval prints 100x).
struct ClearResult {
  // Integer fields (main, then CLR_Frames). Kept as double: class averaging sums them over the
  // classes but averages the float fields, and TrackEval's arithmetic on them is in floats.
  double clr_tp = 0, clr_fn = 0, clr_fp = 0, idsw = 0, mt = 0, pt = 0, ml = 0, frag = 0;
  double clr_frames = 0;
  // Float fields.
  double mota = 0, motp = 0, moda = 0, clr_re = 0, clr_pr = 0, mtr = 0, ptr = 0, mlr = 0,
         smota = 0;
  double clr_f1 = 0, fp_per_frame = 0, motal = 0, motp_sum = 0;

  // Every field under its TrackEval name: MOTA, MOTP, ..., MOTP_sum, CLR_TP, ..., CLR_Frames.
  std::vector<NamedValue> fields() const;
};

// CLEAR.eval_sequence with TrackEval's threshold 0.5.
ClearResult computeClear(const EvalSequence& sequence);

// CLEAR.combine_sequences: the integer fields and MOTP_sum summed, the rest recomputed.
ClearResult combineClearSequences(const std::vector<ClearResult>& per_sequence);
// CLEAR.combine_classes_det_averaged: the same sums over classes.
ClearResult combineClearClassesDetAveraged(const std::vector<ClearResult>& per_class);
// CLEAR.combine_classes_class_averaged: over the classes with CLR_TP + CLR_FN + CLR_FP > 0, the
// integer fields summed and every float field (MOTP_sum included) the plain mean; NaN floats when
// no class has any detection, as np.mean([]).
ClearResult combineClearClassesClassAveraged(const std::vector<ClearResult>& per_class);

}  // namespace cort::metrics
