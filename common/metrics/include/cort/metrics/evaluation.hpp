#pragma once
// All metrics of one sequence, and the combinations TrackEval's Evaluator.evaluate makes:
// per class over the sequences (COMBINED_SEQ), then over the classes, class-averaged
// ("cls_comb_cls_av") and detection-averaged ("cls_comb_det_av").

#include <string>
#include <vector>

#include "cort/metrics/clear.hpp"
#include "cort/metrics/count.hpp"
#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/hota.hpp"
#include "cort/metrics/identity.hpp"

namespace cort::metrics {

struct MetricResults {
  HotaResult hota;
  ClearResult clear;
  IdentityResult identity;
  CountResult count;
};

// Every metric's eval_sequence.
MetricResults evaluateSequence(const EvalSequence& sequence);
// Every metric's combine_sequences.
MetricResults combineSequences(const std::vector<MetricResults>& per_sequence);
// Every metric's combine_classes_class_averaged (HOTA with its default ignore_empty_classes=False).
MetricResults combineClassesClassAveraged(const std::vector<MetricResults>& per_class);
// Every metric's combine_classes_det_averaged.
MetricResults combineClassesDetAveraged(const std::vector<MetricResults>& per_class);

struct SequenceResults {
  std::string sequence;
  MetricResults metrics;
};

struct ClassResults {
  std::string class_name;
  std::vector<SequenceResults> sequences;  // sorted by name, as TrackEval evaluates sorted(seq_list)
  MetricResults combined;                  // COMBINED_SEQ
};

struct EvaluationResults {
  std::vector<ClassResults> classes;
  MetricResults class_averaged;  // cls_comb_cls_av
  MetricResults det_averaged;    // cls_comb_det_av
  std::size_t num_sequences = 0;
};

// Sorts each class's sequences by name and fills `combined`, `class_averaged`, `det_averaged`
// and `num_sequences` from them.
void combineResults(EvaluationResults& results);

}  // namespace cort::metrics
