// Port of trackeval/metrics/identity.py (class Identity).
//
// TrackEval solves one (G + T) x (G + T) assignment: gt ids as rows plus one "unmatched" row per
// tracker id, tracker ids as columns plus one "unmatched" column per gt id, with
//   fn_mat[g, t] = gt_id_count[g] - potential_matches_count[g, t],   fn_mat[g, T + g] = gt_id_count[g]
//   fp_mat[g, t] = tracker_id_count[t] - potential_matches_count[g, t], fp_mat[G + t, t] = tracker_id_count[t]
//   1e10 on the other "unmatched" entries of those blocks, 0 in the unmatched x unmatched block,
// and reads IDFN and IDFP off the optimal assignment of fn_mat + fp_mat.
//
// Ids that never overlap (no frame with similarity >= 0.5) share no cost structure: any optimal
// assignment of the whole matrix restricted to a connected component of the "overlaps at least
// once" graph is an optimal assignment of that component's own fn/fp matrices, and every
// optimum has the same IDFN and IDFP (both equal count - sum of matched potential counts, and
// the optimum maximises that sum). So the same matrices are built and solved per component:
// identical figures, without the (G + T)^2 memory and cubic time of one matrix for a sequence
// with thousands of ids. An id with no overlap at all is its own component, whose 1 x 1 problem
// is "unmatched": all its dets are IDFN (gt) or IDFP (tracker).

#include "cort/metrics/identity.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <utility>

#include "scipy_lsa.hpp"

namespace cort::metrics {

namespace {

constexpr double kThreshold = 0.5;     // Identity's self.threshold (compared with >=, no eps)
constexpr double kForbidden = 1e10;    // TrackEval's cost for a wrong "unmatched" slot

void computeFinalFields(IdentityResult& r) {
  r.idr = r.idtp / std::max(1.0, r.idtp + r.idfn);
  r.idp = r.idtp / std::max(1.0, r.idtp + r.idfp);
  r.idf1 = r.idtp / std::max(1.0, r.idtp + 0.5 * r.idfp + 0.5 * r.idfn);
}

IdentityResult sumCounts(const std::vector<IdentityResult>& parts) {
  IdentityResult res;
  for (const IdentityResult& p : parts) {
    res.idtp += p.idtp;
    res.idfn += p.idfn;
    res.idfp += p.idfp;
  }
  computeFinalFields(res);
  return res;
}

struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

}  // namespace

std::vector<NamedValue> IdentityResult::fields() const {
  return {{"IDF1", idf1, false}, {"IDR", idr, false},  {"IDP", idp, false},
          {"IDTP", idtp, true},  {"IDFN", idfn, true}, {"IDFP", idfp, true}};
}

IdentityResult computeIdentity(const EvalSequence& seq) {
  IdentityResult res;
  // "Return result quickly if tracker or gt sequence is empty".
  if (seq.num_tracker_dets == 0) {
    res.idfn = static_cast<double>(seq.num_gt_dets);
    return res;
  }
  if (seq.num_gt_dets == 0) {
    res.idfp = static_cast<double>(seq.num_tracker_dets);
    return res;
  }

  const int num_gt = seq.num_gt_ids;
  const int num_tracker = seq.num_tracker_ids;
  std::vector<double> gt_id_count(static_cast<std::size_t>(num_gt), 0.0);
  std::vector<double> tracker_id_count(static_cast<std::size_t>(num_tracker), 0.0);
  // potential_matches_count: frames in which the pair's similarity >= threshold.
  std::unordered_map<std::uint64_t, double> potential;
  for (const EvalFrame& frame : seq.frames) {
    for (std::size_t i = 0; i < frame.gt_ids.size(); ++i) {
      for (std::size_t j = 0; j < frame.tracker_ids.size(); ++j) {
        if (frame.similarity(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) >= kThreshold) {
          potential[(static_cast<std::uint64_t>(frame.gt_ids[i]) << 32) |
                    static_cast<std::uint32_t>(frame.tracker_ids[j])] += 1;
        }
      }
    }
    for (const int g : frame.gt_ids) gt_id_count[static_cast<std::size_t>(g)] += 1;
    for (const int t : frame.tracker_ids) tracker_id_count[static_cast<std::size_t>(t)] += 1;
  }

  // Connected components over nodes 0..G-1 (gt ids) and G..G+T-1 (tracker ids).
  DisjointSets sets(num_gt + num_tracker);
  for (const auto& entry : potential) {
    sets.unite(static_cast<int>(entry.first >> 32),
               num_gt + static_cast<int>(entry.first & 0xffffffffu));
  }
  std::unordered_map<int, std::pair<std::vector<int>, std::vector<int>>> components;
  for (int g = 0; g < num_gt; ++g) components[sets.find(g)].first.push_back(g);
  for (int t = 0; t < num_tracker; ++t) components[sets.find(num_gt + t)].second.push_back(t);

  JonkerVolgenantAssignment solver;
  CostMatrix fn_mat, fp_mat, cost;
  double idfn = 0.0, idfp = 0.0;
  for (const auto& [root, members] : components) {
    const std::vector<int>& gts = members.first;
    const std::vector<int>& trackers = members.second;
    if (trackers.empty()) {  // gt ids overlapping nothing: unmatched
      for (const int g : gts) idfn += gt_id_count[static_cast<std::size_t>(g)];
      continue;
    }
    if (gts.empty()) {  // tracker ids overlapping nothing: unmatched
      for (const int t : trackers) idfp += tracker_id_count[static_cast<std::size_t>(t)];
      continue;
    }
    // The component's fn_mat and fp_mat, laid out exactly as TrackEval lays out the whole ones.
    const Eigen::Index ng = static_cast<Eigen::Index>(gts.size());
    const Eigen::Index nt = static_cast<Eigen::Index>(trackers.size());
    const Eigen::Index n = ng + nt;
    fn_mat.setZero(n, n);
    fp_mat.setZero(n, n);
    fp_mat.block(ng, 0, nt, nt).setConstant(kForbidden);
    fn_mat.block(0, nt, ng, ng).setConstant(kForbidden);
    for (Eigen::Index g = 0; g < ng; ++g) {
      const double count = gt_id_count[static_cast<std::size_t>(gts[static_cast<std::size_t>(g)])];
      fn_mat.block(g, 0, 1, nt).setConstant(count);
      fn_mat(g, nt + g) = count;
    }
    for (Eigen::Index t = 0; t < nt; ++t) {
      const double count = tracker_id_count[static_cast<std::size_t>(trackers[static_cast<std::size_t>(t)])];
      fp_mat.block(0, t, ng, 1).setConstant(count);
      fp_mat(t + ng, t) = count;
    }
    for (Eigen::Index g = 0; g < ng; ++g) {
      for (Eigen::Index t = 0; t < nt; ++t) {
        const auto it = potential.find(
            (static_cast<std::uint64_t>(gts[static_cast<std::size_t>(g)]) << 32) |
            static_cast<std::uint32_t>(trackers[static_cast<std::size_t>(t)]));
        if (it == potential.end()) continue;
        fn_mat(g, t) -= it->second;
        fp_mat(g, t) -= it->second;
      }
    }
    cost = fn_mat + fp_mat;
    for (const auto& [r, c] : detail::linearSumAssignment(solver, cost)) {
      idfn += fn_mat(r, c);
      idfp += fp_mat(r, c);
    }
  }

  // res['IDTP'] = gt_id_count.sum() - res['IDFN']
  double gt_total = 0.0;
  for (const double c : gt_id_count) gt_total += c;
  res.idfn = idfn;
  res.idfp = idfp;
  res.idtp = gt_total - idfn;
  computeFinalFields(res);
  return res;
}

IdentityResult combineIdentitySequences(const std::vector<IdentityResult>& per_sequence) {
  return sumCounts(per_sequence);
}

IdentityResult combineIdentityClassesDetAveraged(const std::vector<IdentityResult>& per_class) {
  return sumCounts(per_class);
}

IdentityResult combineIdentityClassesClassAveraged(const std::vector<IdentityResult>& per_class) {
  IdentityResult res;
  std::size_t used = 0;
  for (const IdentityResult& r : per_class) {
    if (!(r.idtp + r.idfn + r.idfp > 0)) continue;
    ++used;
    res.idtp += r.idtp;
    res.idfn += r.idfn;
    res.idfp += r.idfp;
    res.idf1 += r.idf1;
    res.idr += r.idr;
    res.idp += r.idp;
  }
  const double n = static_cast<double>(used);  // 0 gives NaN scores, like np.mean([])
  res.idf1 /= n;
  res.idr /= n;
  res.idp /= n;
  return res;
}

}  // namespace cort::metrics
