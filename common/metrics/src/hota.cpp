// Port of trackeval/metrics/hota.py (class HOTA). Each step names the Python it mirrors.
//
// TrackEval keeps dense num_gt_ids x num_tracker_ids matrices (potential_matches_count, one
// matches_count per alpha). Only id pairs that overlap somewhere are ever non-zero, so they are
// kept sparse here, keyed by (gt id, tracker id): the same numbers, accumulated in the same
// frame order, without the quadratic memory a tracker with thousands of ids would need.

#include "cort/metrics/hota.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

#include "cort/metrics/numpy_sum.hpp"
#include "scipy_lsa.hpp"

namespace cort::metrics {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // np.finfo('float').eps

using PairKey = std::uint64_t;
PairKey pairKey(int gt_id, int tracker_id) {
  return (static_cast<PairKey>(static_cast<std::uint32_t>(gt_id)) << 32) |
         static_cast<std::uint32_t>(tracker_id);
}
int gtOf(PairKey key) { return static_cast<int>(key >> 32); }
int trackerOf(PairKey key) { return static_cast<int>(key & 0xffffffffu); }

// HOTA._compute_final_fields.
void computeFinalFields(HotaResult& r) {
  for (int a = 0; a < kNumHotaAlphas; ++a) {
    r.det_re[a] = r.tp[a] / std::max(1.0, r.tp[a] + r.fn[a]);
    r.det_pr[a] = r.tp[a] / std::max(1.0, r.tp[a] + r.fp[a]);
    r.det_a[a] = r.tp[a] / std::max(1.0, r.tp[a] + r.fn[a] + r.fp[a]);
    r.hota[a] = std::sqrt(r.det_a[a] * r.ass_a[a]);
    r.owta[a] = std::sqrt(r.det_re[a] * r.ass_a[a]);
  }
  r.hota_0 = r.hota[0];
  r.loc_a_0 = r.loc_a[0];
  r.hota_loc_a_0 = r.hota_0 * r.loc_a_0;
}

// How many alphas a match of similarity s passes: `similarity >= alpha - eps` holds for a prefix
// of the increasing alphas.
int alphasPassed(double similarity) {
  const AlphaArray& alphas = hotaAlphas();
  int k = 0;
  while (k < kNumHotaAlphas && similarity >= alphas[k] - kEps) ++k;
  return k;
}

}  // namespace

const AlphaArray& hotaAlphas() {
  static const AlphaArray alphas = [] {
    AlphaArray a{};
    const double start = 0.05;
    const double delta = (start + 0.05) - start;  // numpy's fill step: buffer[1] - buffer[0]
    for (int i = 0; i < kNumHotaAlphas; ++i) a[i] = start + i * delta;
    return a;
  }();
  return alphas;
}

double alphaMean(const AlphaArray& values) { return numpyMean(values.data(), values.size()); }

std::vector<std::pair<const char*, const AlphaArray*>> HotaResult::arrayFields() const {
  return {{"HOTA", &hota},     {"DetA", &det_a},   {"AssA", &ass_a},     {"DetRe", &det_re},
          {"DetPr", &det_pr},  {"AssRe", &ass_re}, {"AssPr", &ass_pr},   {"LocA", &loc_a},
          {"OWTA", &owta},     {"HOTA_TP", &tp},   {"HOTA_FN", &fn},     {"HOTA_FP", &fp}};
}

std::vector<NamedValue> HotaResult::scalarFields() const {
  return {{"HOTA(0)", hota_0, false}, {"LocA(0)", loc_a_0, false},
          {"HOTALocA(0)", hota_loc_a_0, false}};
}

HotaResult computeHota(const EvalSequence& seq) {
  HotaResult res;

  // "Return result quickly if tracker or gt sequence is empty": only the counts and LocA = 1.
  if (seq.num_tracker_dets == 0) {
    res.fn.fill(static_cast<double>(seq.num_gt_dets));
    res.loc_a.fill(1.0);
    res.loc_a_0 = 1.0;
    return res;
  }
  if (seq.num_gt_dets == 0) {
    res.fp.fill(static_cast<double>(seq.num_tracker_dets));
    res.loc_a.fill(1.0);
    res.loc_a_0 = 1.0;
    return res;
  }

  std::vector<double> gt_id_count(static_cast<std::size_t>(seq.num_gt_ids), 0.0);
  std::vector<double> tracker_id_count(static_cast<std::size_t>(seq.num_tracker_ids), 0.0);
  // potential_matches_count, later overwritten in place by global_alignment_score.
  std::unordered_map<PairKey, double> alignment;
  alignment.reserve(static_cast<std::size_t>(seq.num_gt_dets));

  // First loop: accumulate each id pair's similarity normalised like an IoU between the pair's
  // and all other dets in the frame:
  //   sim_iou_denom = similarity.sum(0)[np.newaxis, :] + similarity.sum(1)[:, np.newaxis] - similarity
  //   sim_iou[mask] = similarity[mask] / sim_iou_denom[mask], mask = denom > 0 + eps
  std::vector<double> col_sum, row_sum;
  for (const EvalFrame& frame : seq.frames) {
    const Eigen::Index ng = static_cast<Eigen::Index>(frame.gt_ids.size());
    const Eigen::Index nt = static_cast<Eigen::Index>(frame.tracker_ids.size());
    if (ng > 0 && nt > 0) {
      const Eigen::MatrixXd& sim = frame.similarity;
      // sum(0) adds rows in order; sum(1) runs numpy's pairwise sum along each (contiguous in
      // numpy, strided in Eigen's column-major storage) row.
      col_sum.assign(static_cast<std::size_t>(nt), 0.0);
      for (Eigen::Index i = 0; i < ng; ++i) {
        for (Eigen::Index j = 0; j < nt; ++j) col_sum[static_cast<std::size_t>(j)] += sim(i, j);
      }
      row_sum.resize(static_cast<std::size_t>(ng));
      for (Eigen::Index i = 0; i < ng; ++i) {
        row_sum[static_cast<std::size_t>(i)] =
            numpyPairwiseSum(sim.data() + i, static_cast<std::size_t>(nt), static_cast<std::size_t>(ng));
      }
      for (Eigen::Index i = 0; i < ng; ++i) {
        for (Eigen::Index j = 0; j < nt; ++j) {
          const double s = sim(i, j);
          const double denom = col_sum[static_cast<std::size_t>(j)] + row_sum[static_cast<std::size_t>(i)] - s;
          if (!(denom > 0 + kEps)) continue;
          const double sim_iou = s / denom;
          if (sim_iou == 0.0) continue;  // adding 0 changes nothing; keeps the map sparse
          alignment[pairKey(frame.gt_ids[static_cast<std::size_t>(i)],
                            frame.tracker_ids[static_cast<std::size_t>(j)])] += sim_iou;
        }
      }
    }
    for (const int g : frame.gt_ids) gt_id_count[static_cast<std::size_t>(g)] += 1;
    for (const int t : frame.tracker_ids) tracker_id_count[static_cast<std::size_t>(t)] += 1;
  }

  // global_alignment_score = potential_matches_count / (gt_id_count + tracker_id_count - potential_matches_count)
  for (auto& [key, value] : alignment) {
    const double potential = value;
    value = potential / (gt_id_count[static_cast<std::size_t>(gtOf(key))] +
                         tracker_id_count[static_cast<std::size_t>(trackerOf(key))] - potential);
  }

  // Second loop: per frame, the Hungarian matching maximising global_alignment_score *
  // similarity, then per alpha the matches whose similarity >= alpha - eps.
  JonkerVolgenantAssignment solver;
  CostMatrix cost;
  // (id pair, number of alphas the match passes) for every match passing at least one alpha:
  // the matches_counts[a] matrices, gathered sparsely.
  std::vector<std::pair<PairKey, int>> matched_pairs;
  matched_pairs.reserve(static_cast<std::size_t>(std::min(seq.num_gt_dets, seq.num_tracker_dets)));
  std::vector<std::pair<double, int>> frame_matches;  // (similarity, alphas passed), row order
  for (const EvalFrame& frame : seq.frames) {
    const Eigen::Index ng = static_cast<Eigen::Index>(frame.gt_ids.size());
    const Eigen::Index nt = static_cast<Eigen::Index>(frame.tracker_ids.size());
    if (ng == 0) {
      for (int a = 0; a < kNumHotaAlphas; ++a) res.fp[a] += static_cast<double>(nt);
      continue;
    }
    if (nt == 0) {
      for (int a = 0; a < kNumHotaAlphas; ++a) res.fn[a] += static_cast<double>(ng);
      continue;
    }
    const Eigen::MatrixXd& sim = frame.similarity;
    // score_mat = global_alignment_score[gt_ids_t[:, None], tracker_ids_t[None, :]] * similarity;
    // linear_sum_assignment(-score_mat).
    cost.resize(ng, nt);
    for (Eigen::Index i = 0; i < ng; ++i) {
      for (Eigen::Index j = 0; j < nt; ++j) {
        const double s = sim(i, j);
        double score = 0.0;  // an unseen pair's alignment is 0 (and 0 * s = 0)
        const auto it = alignment.find(pairKey(frame.gt_ids[static_cast<std::size_t>(i)],
                                               frame.tracker_ids[static_cast<std::size_t>(j)]));
        if (it != alignment.end()) score = it->second * s;
        cost(i, j) = -score;
      }
    }
    const auto matches = detail::linearSumAssignment(solver, cost);
    frame_matches.clear();
    for (const auto& [r, c] : matches) {
      const double s = sim(r, c);
      const int passed = alphasPassed(s);
      frame_matches.emplace_back(s, passed);
      if (passed > 0) {
        matched_pairs.emplace_back(pairKey(frame.gt_ids[static_cast<std::size_t>(r)],
                                           frame.tracker_ids[static_cast<std::size_t>(c)]),
                                   passed);
      }
    }
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      int num_matches = 0;
      double similarity_sum = 0.0;  // sum(similarity[alpha_match_rows, alpha_match_cols])
      for (const auto& [s, passed] : frame_matches) {
        if (passed <= a) continue;
        ++num_matches;
        similarity_sum += s;
      }
      res.tp[a] += num_matches;
      res.fn[a] += static_cast<double>(ng - num_matches);
      res.fp[a] += static_cast<double>(nt - num_matches);
      if (num_matches > 0) res.loc_a[a] += similarity_sum;
    }
  }

  // AssA, AssRe, AssPr per alpha: per id pair, then averaged over the TPs:
  //   ass_a = matches_count / max(1, gt_id_count + tracker_id_count - matches_count)
  //   AssA  = sum(matches_count * ass_a) / max(1, HOTA_TP)
  // Pairs are visited in row-major (gt, tracker) order, as numpy lays the matrix out.
  std::sort(matched_pairs.begin(), matched_pairs.end());
  AlphaArray ass_a_sum{}, ass_re_sum{}, ass_pr_sum{};
  for (std::size_t begin = 0; begin < matched_pairs.size();) {
    const PairKey key = matched_pairs[begin].first;
    std::size_t end = begin;
    AlphaArray count{};  // matches_counts[a][gt, tracker]
    while (end < matched_pairs.size() && matched_pairs[end].first == key) {
      for (int a = 0; a < matched_pairs[end].second; ++a) count[a] += 1;
      ++end;
    }
    const double gt_count = gt_id_count[static_cast<std::size_t>(gtOf(key))];
    const double tracker_count = tracker_id_count[static_cast<std::size_t>(trackerOf(key))];
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      const double m = count[a];
      if (m == 0.0) continue;
      ass_a_sum[a] += m * (m / std::max(1.0, gt_count + tracker_count - m));
      ass_re_sum[a] += m * (m / std::max(1.0, gt_count));
      ass_pr_sum[a] += m * (m / std::max(1.0, tracker_count));
    }
    begin = end;
  }
  for (int a = 0; a < kNumHotaAlphas; ++a) {
    res.ass_a[a] = ass_a_sum[a] / std::max(1.0, res.tp[a]);
    res.ass_re[a] = ass_re_sum[a] / std::max(1.0, res.tp[a]);
    res.ass_pr[a] = ass_pr_sum[a] / std::max(1.0, res.tp[a]);
    // res['LocA'] = np.maximum(1e-10, res['LocA']) / np.maximum(1e-10, res['HOTA_TP'])
    res.loc_a[a] = std::max(1e-10, res.loc_a[a]) / std::max(1e-10, res.tp[a]);
  }
  computeFinalFields(res);
  return res;
}

namespace {

// The body shared by combine_sequences and combine_classes_det_averaged.
HotaResult combineWeighted(const std::vector<HotaResult>& parts) {
  HotaResult res;
  for (const HotaResult& p : parts) {  // _combine_sum
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      res.tp[a] += p.tp[a];
      res.fn[a] += p.fn[a];
      res.fp[a] += p.fp[a];
    }
  }
  // _combine_weighted_av(all_res, field, res, weight_field='HOTA_TP') for AssRe, AssPr, AssA,
  // and LocA weighted by HOTA_TP with the 1e-10 floors.
  AlphaArray ass_re{}, ass_pr{}, ass_a{}, loc_a{};
  for (const HotaResult& p : parts) {
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      ass_re[a] += p.ass_re[a] * p.tp[a];
      ass_pr[a] += p.ass_pr[a] * p.tp[a];
      ass_a[a] += p.ass_a[a] * p.tp[a];
      loc_a[a] += p.loc_a[a] * p.tp[a];
    }
  }
  for (int a = 0; a < kNumHotaAlphas; ++a) {
    res.ass_re[a] = ass_re[a] / std::max(1.0, res.tp[a]);
    res.ass_pr[a] = ass_pr[a] / std::max(1.0, res.tp[a]);
    res.ass_a[a] = ass_a[a] / std::max(1.0, res.tp[a]);
    res.loc_a[a] = std::max(1e-10, loc_a[a]) / std::max(1e-10, res.tp[a]);
  }
  computeFinalFields(res);
  return res;
}

bool hasAnyDetection(const HotaResult& r) {
  for (int a = 0; a < kNumHotaAlphas; ++a) {
    if (r.tp[a] + r.fn[a] + r.fp[a] > 0 + kEps) return true;
  }
  return false;
}

}  // namespace

HotaResult combineHotaSequences(const std::vector<HotaResult>& per_sequence) {
  return combineWeighted(per_sequence);
}

HotaResult combineHotaClassesDetAveraged(const std::vector<HotaResult>& per_class) {
  return combineWeighted(per_class);
}

HotaResult combineHotaClassesClassAveraged(const std::vector<HotaResult>& per_class,
                                           bool ignore_empty_classes) {
  std::vector<const HotaResult*> used;
  for (const HotaResult& r : per_class) {
    if (!ignore_empty_classes || hasAnyDetection(r)) used.push_back(&r);
  }
  HotaResult res;
  for (const HotaResult* r : used) {
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      res.tp[a] += r->tp[a];
      res.fn[a] += r->fn[a];
      res.fp[a] += r->fp[a];
    }
  }
  // np.mean([v[field] for v in ...], axis=0): classes added in order, divided by their number
  // (NaN when there are none, as np.mean of an empty list).
  const double n = static_cast<double>(used.size());
  auto mean_array = [&](AlphaArray HotaResult::*field) {
    AlphaArray out{};
    for (const HotaResult* r : used) {
      for (int a = 0; a < kNumHotaAlphas; ++a) out[a] += (r->*field)[a];
    }
    for (int a = 0; a < kNumHotaAlphas; ++a) out[a] /= n;
    res.*field = out;
  };
  for (AlphaArray HotaResult::*field :
       {&HotaResult::hota, &HotaResult::det_a, &HotaResult::ass_a, &HotaResult::det_re,
        &HotaResult::det_pr, &HotaResult::ass_re, &HotaResult::ass_pr, &HotaResult::loc_a,
        &HotaResult::owta}) {
    mean_array(field);
  }
  auto mean_scalar = [&](double HotaResult::*field) {
    double sum = 0.0;
    for (const HotaResult* r : used) sum += r->*field;
    res.*field = sum / n;
  };
  mean_scalar(&HotaResult::hota_0);
  mean_scalar(&HotaResult::loc_a_0);
  mean_scalar(&HotaResult::hota_loc_a_0);
  return res;
}

}  // namespace cort::metrics
