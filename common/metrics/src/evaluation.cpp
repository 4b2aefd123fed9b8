#include "cort/metrics/evaluation.hpp"

#include <algorithm>

namespace cort::metrics {

namespace {

template <typename Result, typename Combine>
Result combineField(const std::vector<MetricResults>& parts, Result MetricResults::*field,
                    Combine combine) {
  std::vector<Result> values;
  values.reserve(parts.size());
  for (const MetricResults& p : parts) values.push_back(p.*field);
  return combine(values);
}

}  // namespace

MetricResults evaluateSequence(const EvalSequence& sequence) {
  MetricResults out;
  out.hota = computeHota(sequence);
  out.clear = computeClear(sequence);
  out.identity = computeIdentity(sequence);
  out.count = computeCount(sequence);
  return out;
}

MetricResults combineSequences(const std::vector<MetricResults>& parts) {
  MetricResults out;
  out.hota = combineField(parts, &MetricResults::hota, combineHotaSequences);
  out.clear = combineField(parts, &MetricResults::clear, combineClearSequences);
  out.identity = combineField(parts, &MetricResults::identity, combineIdentitySequences);
  out.count = combineField(parts, &MetricResults::count, combineCounts);
  return out;
}

MetricResults combineClassesClassAveraged(const std::vector<MetricResults>& parts) {
  MetricResults out;
  out.hota = combineField(parts, &MetricResults::hota, [](const std::vector<HotaResult>& v) {
    return combineHotaClassesClassAveraged(v, /*ignore_empty_classes=*/false);
  });
  out.clear = combineField(parts, &MetricResults::clear, combineClearClassesClassAveraged);
  out.identity = combineField(parts, &MetricResults::identity, combineIdentityClassesClassAveraged);
  out.count = combineField(parts, &MetricResults::count, combineCounts);
  return out;
}

MetricResults combineClassesDetAveraged(const std::vector<MetricResults>& parts) {
  MetricResults out;
  out.hota = combineField(parts, &MetricResults::hota, combineHotaClassesDetAveraged);
  out.clear = combineField(parts, &MetricResults::clear, combineClearClassesDetAveraged);
  out.identity = combineField(parts, &MetricResults::identity, combineIdentityClassesDetAveraged);
  out.count = combineField(parts, &MetricResults::count, combineCounts);
  return out;
}

void combineResults(EvaluationResults& results) {
  std::vector<MetricResults> per_class;
  results.num_sequences = 0;
  for (ClassResults& cls : results.classes) {
    std::sort(cls.sequences.begin(), cls.sequences.end(),
              [](const SequenceResults& a, const SequenceResults& b) { return a.sequence < b.sequence; });
    std::vector<MetricResults> per_sequence;
    per_sequence.reserve(cls.sequences.size());
    for (const SequenceResults& s : cls.sequences) per_sequence.push_back(s.metrics);
    cls.combined = combineSequences(per_sequence);
    per_class.push_back(cls.combined);
    results.num_sequences = std::max(results.num_sequences, cls.sequences.size());
  }
  results.class_averaged = combineClassesClassAveraged(per_class);
  results.det_averaged = combineClassesDetAveraged(per_class);
}

}  // namespace cort::metrics
