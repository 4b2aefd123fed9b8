#pragma once
// The identity metrics (Ristani et al., ECCV-W 2016: IDF1, IDR, IDP) as TrackEval's
// trackeval/metrics/identity.py computes them: one bipartite assignment of gt ids to tracker
// ids over the whole sequence, minimising IDFN + IDFP, where a pair's matches are the frames in
// which their similarity is >= 0.5.

#include <vector>

#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/field.hpp"

namespace cort::metrics {

struct IdentityResult {
  double idtp = 0, idfn = 0, idfp = 0;  // integer fields
  double idf1 = 0, idr = 0, idp = 0;    // fractions

  // IDF1, IDR, IDP, IDTP, IDFN, IDFP (TrackEval's order).
  std::vector<NamedValue> fields() const;
};

// Identity.eval_sequence with TrackEval's threshold 0.5.
IdentityResult computeIdentity(const EvalSequence& sequence);

// Identity.combine_sequences / combine_classes_det_averaged: counts summed, scores recomputed.
IdentityResult combineIdentitySequences(const std::vector<IdentityResult>& per_sequence);
IdentityResult combineIdentityClassesDetAveraged(const std::vector<IdentityResult>& per_class);
// Identity.combine_classes_class_averaged: over classes with IDTP + IDFN + IDFP > 0, counts
// summed and scores averaged (NaN when there is no such class).
IdentityResult combineIdentityClassesClassAveraged(const std::vector<IdentityResult>& per_class);

}  // namespace cort::metrics
