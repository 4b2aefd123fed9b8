// Port of trackeval/metrics/clear.py (class CLEAR).

#include "cort/metrics/clear.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scipy_lsa.hpp"

namespace cort::metrics {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // np.finfo('float').eps
constexpr double kThreshold = 0.5;                               // CLEAR's self.threshold
// score_mat = 1000 * (tracker id == gt's tracker id in the previous timestep) + similarity: the
// bonus outweighs any sum of similarities, so continuing a track always wins over MOTP.
constexpr double kContinuationBonus = 1000.0;
constexpr int kNone = -1;  // TrackEval's NaN in prev_tracker_id / prev_timestep_tracker_id

// CLEAR._compute_final_fields.
void computeFinalFields(ClearResult& r) {
  const double num_gt_ids = r.mt + r.ml + r.pt;
  r.mtr = r.mt / std::max(1.0, num_gt_ids);
  r.mlr = r.ml / std::max(1.0, num_gt_ids);
  r.ptr = r.pt / std::max(1.0, num_gt_ids);
  r.clr_re = r.clr_tp / std::max(1.0, r.clr_tp + r.clr_fn);
  r.clr_pr = r.clr_tp / std::max(1.0, r.clr_tp + r.clr_fp);
  r.moda = (r.clr_tp - r.clr_fp) / std::max(1.0, r.clr_tp + r.clr_fn);
  r.mota = (r.clr_tp - r.clr_fp - r.idsw) / std::max(1.0, r.clr_tp + r.clr_fn);
  r.motp = r.motp_sum / std::max(1.0, r.clr_tp);
  r.smota = (r.motp_sum - r.clr_fp - r.idsw) / std::max(1.0, r.clr_tp + r.clr_fn);
  r.clr_f1 = r.clr_tp / std::max(1.0, r.clr_tp + 0.5 * r.clr_fn + 0.5 * r.clr_fp);
  r.fp_per_frame = r.clr_fp / std::max(1.0, r.clr_frames);
  const double safe_log_idsw = r.idsw > 0 ? std::log10(r.idsw) : r.idsw;
  r.motal = (r.clr_tp - r.clr_fp - safe_log_idsw) / std::max(1.0, r.clr_tp + r.clr_fn);
}

ClearResult sumFields(const std::vector<ClearResult>& parts) {
  ClearResult res;
  for (const ClearResult& p : parts) {  // summed_fields = integer_fields + ['MOTP_sum']
    res.clr_tp += p.clr_tp;
    res.clr_fn += p.clr_fn;
    res.clr_fp += p.clr_fp;
    res.idsw += p.idsw;
    res.mt += p.mt;
    res.pt += p.pt;
    res.ml += p.ml;
    res.frag += p.frag;
    res.clr_frames += p.clr_frames;
    res.motp_sum += p.motp_sum;
  }
  computeFinalFields(res);
  return res;
}

}  // namespace

std::vector<NamedValue> ClearResult::fields() const {
  return {{"MOTA", mota, false},         {"MOTP", motp, false},       {"MODA", moda, false},
          {"CLR_Re", clr_re, false},     {"CLR_Pr", clr_pr, false},   {"MTR", mtr, false},
          {"PTR", ptr, false},           {"MLR", mlr, false},         {"sMOTA", smota, false},
          {"CLR_F1", clr_f1, false},     {"FP_per_frame", fp_per_frame, false},
          {"MOTAL", motal, false},       {"MOTP_sum", motp_sum, false},
          {"CLR_TP", clr_tp, true},      {"CLR_FN", clr_fn, true},    {"CLR_FP", clr_fp, true},
          {"IDSW", idsw, true},          {"MT", mt, true},            {"PT", pt, true},
          {"ML", ml, true},              {"Frag", frag, true},        {"CLR_Frames", clr_frames, true}};
}

ClearResult computeClear(const EvalSequence& seq) {
  ClearResult res;

  // "Return result quickly if tracker or gt sequence is empty" (CLR_Frames stays 0 there).
  if (seq.num_tracker_dets == 0) {
    res.clr_fn = static_cast<double>(seq.num_gt_dets);
    res.ml = seq.num_gt_ids;
    res.mlr = 1.0;
    return res;
  }
  if (seq.num_gt_dets == 0) {
    res.clr_fp = static_cast<double>(seq.num_tracker_dets);
    res.mlr = 1.0;
    return res;
  }

  const std::size_t num_gt_ids = static_cast<std::size_t>(seq.num_gt_ids);
  std::vector<double> gt_id_count(num_gt_ids, 0.0);       // for MT/ML/PT
  std::vector<double> gt_matched_count(num_gt_ids, 0.0);  // for MT/ML/PT
  std::vector<double> gt_frag_count(num_gt_ids, 0.0);     // for Frag
  // IDSWs are scored against the last tracker id each gt had, however long ago
  // (prev_tracker_id), but the matching bonus only continues the previous timestep's pairs
  // (prev_timestep_tracker_id). kNone is TrackEval's NaN.
  std::vector<int> prev_tracker_id(num_gt_ids, kNone);
  std::vector<int> prev_timestep_tracker_id(num_gt_ids, kNone);
  std::vector<int> tracked_last_timestep;  // gt ids whose prev_timestep_tracker_id is set

  JonkerVolgenantAssignment solver;
  CostMatrix cost;
  std::vector<std::pair<int, int>> matched;  // (row, col) after the > 0 + eps filter
  for (const EvalFrame& frame : seq.frames) {
    const Eigen::Index ng = static_cast<Eigen::Index>(frame.gt_ids.size());
    const Eigen::Index nt = static_cast<Eigen::Index>(frame.tracker_ids.size());
    // Frames without gt or without tracker dets: counted, and (as in TrackEval) the previous
    // timestep's pairs are left as they were, not cleared.
    if (ng == 0) {
      res.clr_fp += static_cast<double>(nt);
      continue;
    }
    if (nt == 0) {
      res.clr_fn += static_cast<double>(ng);
      for (const int g : frame.gt_ids) gt_id_count[static_cast<std::size_t>(g)] += 1;
      continue;
    }

    // score_mat = 1000 * (tracker_ids_t == prev_timestep_tracker_id[gt_ids_t]) + similarity,
    // zeroed where similarity < threshold - eps; linear_sum_assignment(-score_mat).
    const Eigen::MatrixXd& sim = frame.similarity;
    cost.resize(ng, nt);
    for (Eigen::Index i = 0; i < ng; ++i) {
      const int prev = prev_timestep_tracker_id[static_cast<std::size_t>(frame.gt_ids[static_cast<std::size_t>(i)])];
      for (Eigen::Index j = 0; j < nt; ++j) {
        const double s = sim(i, j);
        double score = (prev != kNone && frame.tracker_ids[static_cast<std::size_t>(j)] == prev ? kContinuationBonus : 0.0) + s;
        if (s < kThreshold - kEps) score = 0.0;
        cost(i, j) = -score;
      }
    }
    matched.clear();
    for (const auto& [r, c] : detail::linearSumAssignment(solver, cost)) {
      if (-cost(r, c) > 0 + kEps) matched.emplace_back(r, c);  // actually_matched_mask
    }

    // IDSW: a matched gt whose last tracker id (any number of frames ago) was a different one.
    for (const auto& [r, c] : matched) {
      const int g = frame.gt_ids[static_cast<std::size_t>(r)];
      const int t = frame.tracker_ids[static_cast<std::size_t>(c)];
      const int prev = prev_tracker_id[static_cast<std::size_t>(g)];
      if (prev != kNone && prev != t) res.idsw += 1;
    }

    // MT/ML/PT/Frag counters and the ids remembered for the next timestep:
    //   not_previously_tracked = isnan(prev_timestep_tracker_id)   (before this frame)
    //   gt_frag_count += not_previously_tracked & currently_tracked
    // Only this frame's matched gts can be currently tracked, so only they are visited.
    for (const int g : frame.gt_ids) gt_id_count[static_cast<std::size_t>(g)] += 1;
    for (const auto& [r, c] : matched) {
      const std::size_t g = static_cast<std::size_t>(frame.gt_ids[static_cast<std::size_t>(r)]);
      gt_matched_count[g] += 1;
      if (prev_timestep_tracker_id[g] == kNone) gt_frag_count[g] += 1;
    }
    for (const int g : tracked_last_timestep) prev_timestep_tracker_id[static_cast<std::size_t>(g)] = kNone;
    tracked_last_timestep.clear();
    double similarity_sum = 0.0;  // sum(similarity[match_rows, match_cols]), in row order
    for (const auto& [r, c] : matched) {
      const int g = frame.gt_ids[static_cast<std::size_t>(r)];
      const int t = frame.tracker_ids[static_cast<std::size_t>(c)];
      prev_tracker_id[static_cast<std::size_t>(g)] = t;
      prev_timestep_tracker_id[static_cast<std::size_t>(g)] = t;
      tracked_last_timestep.push_back(g);
      similarity_sum += sim(r, c);
    }

    const double num_matches = static_cast<double>(matched.size());
    res.clr_tp += num_matches;
    res.clr_fn += static_cast<double>(ng) - num_matches;
    res.clr_fp += static_cast<double>(nt) - num_matches;
    if (num_matches > 0) res.motp_sum += similarity_sum;
  }

  // tracked_ratio = gt_matched_count / gt_id_count over gts that appear; MT > 0.8, PT >= 0.2.
  double mt = 0, tracked_at_least_partly = 0;
  for (std::size_t g = 0; g < num_gt_ids; ++g) {
    if (!(gt_id_count[g] > 0)) continue;
    const double tracked_ratio = gt_matched_count[g] / gt_id_count[g];
    if (tracked_ratio > 0.8) mt += 1;
    if (tracked_ratio >= 0.2) tracked_at_least_partly += 1;
  }
  res.mt = mt;
  res.pt = tracked_at_least_partly - mt;
  res.ml = static_cast<double>(num_gt_ids) - res.mt - res.pt;
  // Frag = sum(gt_frag_count[gt_frag_count > 0] - 1): track starts beyond each gt's first.
  for (const double starts : gt_frag_count) {
    if (starts > 0) res.frag += starts - 1;
  }
  res.motp = res.motp_sum / std::max(1.0, res.clr_tp);
  res.clr_frames = static_cast<double>(seq.numTimesteps());
  computeFinalFields(res);
  return res;
}

ClearResult combineClearSequences(const std::vector<ClearResult>& per_sequence) {
  return sumFields(per_sequence);
}

ClearResult combineClearClassesDetAveraged(const std::vector<ClearResult>& per_class) {
  return sumFields(per_class);
}

ClearResult combineClearClassesClassAveraged(const std::vector<ClearResult>& per_class) {
  std::vector<const ClearResult*> used;
  for (const ClearResult& r : per_class) {
    if (r.clr_tp + r.clr_fn + r.clr_fp > 0) used.push_back(&r);
  }
  ClearResult res;
  const double n = static_cast<double>(used.size());
  for (double ClearResult::*field :
       {&ClearResult::clr_tp, &ClearResult::clr_fn, &ClearResult::clr_fp, &ClearResult::idsw,
        &ClearResult::mt, &ClearResult::pt, &ClearResult::ml, &ClearResult::frag,
        &ClearResult::clr_frames}) {
    double sum = 0.0;
    for (const ClearResult* r : used) sum += r->*field;
    res.*field = sum;
  }
  for (double ClearResult::*field :
       {&ClearResult::mota, &ClearResult::motp, &ClearResult::moda, &ClearResult::clr_re,
        &ClearResult::clr_pr, &ClearResult::mtr, &ClearResult::ptr, &ClearResult::mlr,
        &ClearResult::smota, &ClearResult::clr_f1, &ClearResult::fp_per_frame,
        &ClearResult::motal, &ClearResult::motp_sum}) {
    double sum = 0.0;
    for (const ClearResult* r : used) sum += r->*field;
    res.*field = sum / n;  // NaN when no class has detections, like np.mean([])
  }
  return res;
}

}  // namespace cort::metrics
