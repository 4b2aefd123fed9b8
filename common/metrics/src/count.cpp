#include "cort/metrics/count.hpp"

namespace cort::metrics {

std::vector<NamedValue> CountResult::fields() const {
  return {{"Dets", dets, true}, {"GT_Dets", gt_dets, true}, {"IDs", ids, true}, {"GT_IDs", gt_ids, true}};
}

CountResult computeCount(const EvalSequence& seq) {
  CountResult res;
  res.dets = static_cast<double>(seq.num_tracker_dets);
  res.gt_dets = static_cast<double>(seq.num_gt_dets);
  res.ids = seq.num_tracker_ids;
  res.gt_ids = seq.num_gt_ids;
  return res;
}

CountResult combineCounts(const std::vector<CountResult>& parts) {
  CountResult res;
  for (const CountResult& p : parts) {
    res.dets += p.dets;
    res.gt_dets += p.gt_dets;
    res.ids += p.ids;
    res.gt_ids += p.gt_ids;
  }
  return res;
}

}  // namespace cort::metrics
