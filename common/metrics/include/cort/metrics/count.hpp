#pragma once
// TrackEval's Count metric (trackeval/metrics/count.py), which its Evaluator always runs: the
// numbers of tracker and gt detections and ids after preprocessing.

#include <vector>

#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/field.hpp"

namespace cort::metrics {

struct CountResult {
  double dets = 0;     // Dets: tracker detections
  double gt_dets = 0;  // GT_Dets
  double ids = 0;      // IDs: tracker ids
  double gt_ids = 0;   // GT_IDs

  // Dets, GT_Dets, IDs, GT_IDs.
  std::vector<NamedValue> fields() const;
};

CountResult computeCount(const EvalSequence& sequence);
// Count.combine_sequences and both class combinations: every field summed.
CountResult combineCounts(const std::vector<CountResult>& parts);

}  // namespace cort::metrics
