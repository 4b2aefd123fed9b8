#include "cort/assignment/sparse_assignment.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

#include "cort/assignment/jonker_volgenant.hpp"

namespace cort {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// A component takes the sparse solver when it has at least this many cells and its pairs fill
// at most a quarter of them; smaller or denser ones are faster on a dense matrix.
constexpr long long kSparseMinCells = 4096;
}  // namespace

int ComponentAssignment::find(int node) {
  while (parent_[static_cast<std::size_t>(node)] != node) {
    int& p = parent_[static_cast<std::size_t>(node)];
    p = parent_[static_cast<std::size_t>(p)];  // path halving
    node = p;
  }
  return node;
}

void ComponentAssignment::solveComponent(int k, double max_cost, const std::vector<GatedPair>& pairs) {
  const auto K = static_cast<std::size_t>(k);
  const int nr = component_rows_[K + 1] - component_rows_[K];
  const int nc = component_cols_[K + 1] - component_cols_[K];
  const int* rows = rows_.data() + component_rows_[K];
  const int* cols = cols_.data() + component_cols_[K];
  std::pair<int, int>* out = matches_.data() + match_start_[K];
  if (nr == 1 && nc == 1) {  // its one pair is admissible: matching it is the optimum
    out[0] = {rows[0], cols[0]};
    match_count_[K] = 1;
    return;
  }
  const long long cells = static_cast<long long>(nr) * nc;
  if (cells >= kSparseMinCells && 4LL * (component_pairs_[K + 1] - component_pairs_[K]) <= cells)
    return solveSparseComponent(k, max_cost, pairs);
  // One solver and matrix per thread: components run on any pool thread.
  thread_local JonkerVolgenantAssignment solver;
  thread_local CostMatrix cost;
  cost.resize(nr, nc);
  // A pair that is not admissible sits exactly at the gate: JV's gated objective scores it 0,
  // the same as leaving its row unmatched, and never reports it as a match.
  cost.setConstant(max_cost);
  for (int e = component_pairs_[K]; e < component_pairs_[K + 1]; ++e) {
    const GatedPair& p = pairs[static_cast<std::size_t>(pair_index_[static_cast<std::size_t>(e)])];
    cost(local_row_[static_cast<std::size_t>(p.row)], local_col_[static_cast<std::size_t>(p.col)]) = p.cost;
  }
  const Assignment result = solver.solve(cost, max_cost);
  int n = 0;
  for (const auto& [r, c] : result.matches) out[n++] = {rows[r], cols[c]};
  match_count_[K] = n;
}

void ComponentAssignment::solveSparseComponent(int k, double max_cost, const std::vector<GatedPair>& pairs) {
  const auto K = static_cast<std::size_t>(k);
  const int nr = component_rows_[K + 1] - component_rows_[K];
  const int nc = component_cols_[K + 1] - component_cols_[K];
  const int* rows = rows_.data() + component_rows_[K];
  const int* cols = cols_.data() + component_cols_[K];
  // Per thread, like the dense solver: components run on any pool thread.
  struct Scratch {
    std::vector<int> start, col;  // CSR of the component's rows: local col, cost - max_cost
    std::vector<double> cost;
    std::vector<double> u, v, shortest;
    std::vector<int> path, col4row, row4col, visited_rows, touched;
    std::vector<char> scanned;
  };
  thread_local Scratch w;
  // Columns 0 .. nc-1 are the component's; column nc + r is row r's own "unmatched" column, cost 0.
  const int ncols = nc + nr;
  w.start.assign(static_cast<std::size_t>(nr) + 1, 0);
  for (int e = component_pairs_[K]; e < component_pairs_[K + 1]; ++e) {
    const GatedPair& p = pairs[static_cast<std::size_t>(pair_index_[static_cast<std::size_t>(e)])];
    ++w.start[static_cast<std::size_t>(local_row_[static_cast<std::size_t>(p.row)]) + 1];
  }
  for (int r = 0; r < nr; ++r) w.start[static_cast<std::size_t>(r) + 1] += w.start[static_cast<std::size_t>(r)];
  const auto npairs = static_cast<std::size_t>(w.start[static_cast<std::size_t>(nr)]);
  w.col.resize(npairs);
  w.cost.resize(npairs);
  {
    std::vector<int>& fill = w.path;  // scratch until the searches
    fill.assign(w.start.begin(), w.start.end() - 1);
    for (int e = component_pairs_[K]; e < component_pairs_[K + 1]; ++e) {
      const GatedPair& p = pairs[static_cast<std::size_t>(pair_index_[static_cast<std::size_t>(e)])];
      const int at = fill[static_cast<std::size_t>(local_row_[static_cast<std::size_t>(p.row)])]++;
      w.col[static_cast<std::size_t>(at)] = local_col_[static_cast<std::size_t>(p.col)];
      w.cost[static_cast<std::size_t>(at)] = p.cost - max_cost;  // < 0: better than unmatched
    }
  }
  w.u.assign(static_cast<std::size_t>(nr), 0.0);
  w.v.assign(static_cast<std::size_t>(ncols), 0.0);
  w.shortest.assign(static_cast<std::size_t>(ncols), kInf);
  w.path.assign(static_cast<std::size_t>(ncols), -1);
  w.col4row.assign(static_cast<std::size_t>(nr), -1);
  w.row4col.assign(static_cast<std::size_t>(ncols), -1);
  w.scanned.assign(static_cast<std::size_t>(ncols), 0);

  using Item = std::pair<double, int>;  // (distance, column); ties: the lower column first
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int cur = 0; cur < nr; ++cur) {
    // Dijkstra from row `cur` over reduced costs (non-negative for every assigned row's pairs).
    w.visited_rows.clear();
    w.touched.clear();
    heap = {};
    double lowest = 0.0;
    int i = cur, sink = -1;
    for (;;) {
      w.visited_rows.push_back(i);
      const double base = lowest - w.u[static_cast<std::size_t>(i)];
      const auto relax = [&](int j, double c) {
        const auto J = static_cast<std::size_t>(j);
        if (w.scanned[J]) return;
        const double r = base + c - w.v[J];
        if (r < w.shortest[J]) {
          if (w.shortest[J] == kInf) w.touched.push_back(j);
          w.shortest[J] = r;
          w.path[J] = i;
          heap.emplace(r, j);
        }
      };
      for (int e = w.start[static_cast<std::size_t>(i)]; e < w.start[static_cast<std::size_t>(i) + 1]; ++e)
        relax(w.col[static_cast<std::size_t>(e)], w.cost[static_cast<std::size_t>(e)]);
      relax(nc + i, 0.0);
      int j = -1;
      while (!heap.empty()) {
        const auto [d, c] = heap.top();
        heap.pop();
        if (!w.scanned[static_cast<std::size_t>(c)] && d == w.shortest[static_cast<std::size_t>(c)]) {
          j = c;
          break;
        }
      }
      // Row cur's own column is always reachable; only overflowing potentials end here.
      if (j < 0 || !std::isfinite(w.shortest[static_cast<std::size_t>(j)]))
        throw std::overflow_error("assignment costs are too large to solve");
      lowest = w.shortest[static_cast<std::size_t>(j)];
      w.scanned[static_cast<std::size_t>(j)] = 1;
      if (w.row4col[static_cast<std::size_t>(j)] == -1) {
        sink = j;
        break;
      }
      i = w.row4col[static_cast<std::size_t>(j)];
    }
    // Dual update (as JonkerVolgenantAssignment's), then flip the path.
    w.u[static_cast<std::size_t>(cur)] += lowest;
    for (int r : w.visited_rows)
      if (r != cur) w.u[static_cast<std::size_t>(r)] += lowest - w.shortest[static_cast<std::size_t>(w.col4row[static_cast<std::size_t>(r)])];
    for (int j : w.touched) {
      const auto J = static_cast<std::size_t>(j);
      if (w.scanned[J]) w.v[J] -= lowest - w.shortest[J];
      w.shortest[J] = kInf;
      w.scanned[J] = 0;
    }
    for (int j = sink;;) {
      const int r = w.path[static_cast<std::size_t>(j)];
      w.row4col[static_cast<std::size_t>(j)] = r;
      std::swap(w.col4row[static_cast<std::size_t>(r)], j);
      if (r == cur) break;
    }
  }
  std::pair<int, int>* out = matches_.data() + match_start_[K];
  int n = 0;
  for (int r = 0; r < nr; ++r) {
    const int c = w.col4row[static_cast<std::size_t>(r)];
    if (c < nc) out[n++] = {rows[r], cols[c]};
  }
  match_count_[K] = n;
}

Assignment ComponentAssignment::solve(const std::vector<GatedPair>& pairs, int rows, int cols, double max_cost,
                                      Executor* executor, int parallel_min_cells) {
  const auto R = static_cast<std::size_t>(rows), C = static_cast<std::size_t>(cols);
  parent_.resize(R + C);
  for (std::size_t i = 0; i < R + C; ++i) parent_[i] = static_cast<int>(i);
  for (const GatedPair& p : pairs) {
    const int a = find(p.row), b = find(rows + p.col);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
  // Every parent is a lower node, so one pass in node order points each node at its root: the
  // lookups below are then one load each instead of a walk up the tree.
  for (std::size_t i = 0; i < R + C; ++i) parent_[i] = parent_[static_cast<std::size_t>(parent_[i])];
  const auto root = [&](int node) { return parent_[static_cast<std::size_t>(node)]; };

  // Number the components by first appearance in `pairs`, which is by lowest row.
  component_of_root_.assign(R + C, -1);
  component_of_pair_.resize(pairs.size());
  int n = 0;
  for (std::size_t e = 0; e < pairs.size(); ++e) {
    int& k = component_of_root_[static_cast<std::size_t>(root(pairs[e].row))];
    if (k < 0) k = n++;
    component_of_pair_[e] = k;
  }
  const auto N = static_cast<std::size_t>(n);
  // Rows, cols and pairs of each component, ascending (counting sort keeps the input order).
  component_rows_.assign(N + 1, 0);
  component_cols_.assign(N + 1, 0);
  component_pairs_.assign(N + 1, 0);
  for (std::size_t i = 0; i < R; ++i) {
    const int k = component_of_root_[static_cast<std::size_t>(root(static_cast<int>(i)))];
    if (k >= 0) ++component_rows_[static_cast<std::size_t>(k) + 1];
  }
  for (std::size_t j = 0; j < C; ++j) {
    const int k = component_of_root_[static_cast<std::size_t>(root(rows + static_cast<int>(j)))];
    if (k >= 0) ++component_cols_[static_cast<std::size_t>(k) + 1];
  }
  for (int k : component_of_pair_) ++component_pairs_[static_cast<std::size_t>(k) + 1];
  for (std::size_t k = 0; k < N; ++k) {
    component_rows_[k + 1] += component_rows_[k];
    component_cols_[k + 1] += component_cols_[k];
    component_pairs_[k + 1] += component_pairs_[k];
  }
  rows_.resize(static_cast<std::size_t>(component_rows_[N]));
  cols_.resize(static_cast<std::size_t>(component_cols_[N]));
  pair_index_.resize(pairs.size());
  local_row_.assign(R, -1);
  local_col_.assign(C, -1);
  {
    std::vector<int>& fill = match_count_;  // scratch until the components are solved
    fill.assign(component_rows_.begin(), component_rows_.end() - 1);
    for (std::size_t i = 0; i < R; ++i) {
      const int k = component_of_root_[static_cast<std::size_t>(root(static_cast<int>(i)))];
      if (k < 0) continue;
      const int at = fill[static_cast<std::size_t>(k)]++;
      rows_[static_cast<std::size_t>(at)] = static_cast<int>(i);
      local_row_[i] = at - component_rows_[static_cast<std::size_t>(k)];
    }
    fill.assign(component_cols_.begin(), component_cols_.end() - 1);
    for (std::size_t j = 0; j < C; ++j) {
      const int k = component_of_root_[static_cast<std::size_t>(root(rows + static_cast<int>(j)))];
      if (k < 0) continue;
      const int at = fill[static_cast<std::size_t>(k)]++;
      cols_[static_cast<std::size_t>(at)] = static_cast<int>(j);
      local_col_[j] = at - component_cols_[static_cast<std::size_t>(k)];
    }
    fill.assign(component_pairs_.begin(), component_pairs_.end() - 1);
    for (std::size_t e = 0; e < pairs.size(); ++e)
      pair_index_[static_cast<std::size_t>(fill[static_cast<std::size_t>(component_of_pair_[e])]++)] =
          static_cast<int>(e);
  }

  // Each component writes its matches (at most min(rows, cols)) into its own slot. Tasks are
  // runs of consecutive components of at least parallel_min_cells cells each.
  match_start_.resize(N + 1);
  match_start_[0] = 0;
  match_count_.assign(N, 0);
  item_start_.assign(1, 0);
  largest_cells_ = 0;
  long long total_cells = 0, item_cells = 0;
  for (std::size_t k = 0; k < N; ++k) {
    const int nr = component_rows_[k + 1] - component_rows_[k], nc = component_cols_[k + 1] - component_cols_[k];
    match_start_[k + 1] = match_start_[k] + std::min(nr, nc);
    const long long cells = static_cast<long long>(nr) * nc;
    largest_cells_ = std::max(largest_cells_, cells);
    total_cells += cells;
    item_cells += cells;
    if (item_cells >= parallel_min_cells) {
      item_start_.push_back(static_cast<int>(k) + 1);
      item_cells = 0;
    }
  }
  if (item_start_.back() != n) item_start_.push_back(n);
  matches_.resize(static_cast<std::size_t>(match_start_[N]));
  const int items = static_cast<int>(item_start_.size()) - 1;
  const auto solveItem = [&](int t) {
    for (int k = item_start_[static_cast<std::size_t>(t)]; k < item_start_[static_cast<std::size_t>(t) + 1]; ++k)
      solveComponent(k, max_cost, pairs);
  };
  if (executor != nullptr && items > 1 && total_cells >= parallel_min_cells && executor->hasIdleThread()) {
    executor->run(items, solveItem);
  } else {
    for (int t = 0; t < items; ++t) solveItem(t);
  }

  Assignment out;
  for (std::size_t k = 0; k < N; ++k) {
    const auto* m = matches_.data() + match_start_[k];
    out.matches.insert(out.matches.end(), m, m + match_count_[k]);
  }
  std::sort(out.matches.begin(), out.matches.end());
  // Costs looked up in the sorted pairs (each row's pairs ascending by col).
  std::vector<char>& matched_col = matched_col_;
  matched_col.assign(C, 0);
  std::size_t e = 0;
  std::size_t next_row = 0;
  for (const auto& [r, c] : out.matches) {
    while (next_row < static_cast<std::size_t>(r)) out.unmatched_rows.push_back(static_cast<int>(next_row++));
    ++next_row;
    while (e < pairs.size() && (pairs[e].row < r || (pairs[e].row == r && pairs[e].col < c))) ++e;
    out.total_cost += pairs[e].cost;
    matched_col[static_cast<std::size_t>(c)] = 1;
  }
  while (next_row < R) out.unmatched_rows.push_back(static_cast<int>(next_row++));
  for (std::size_t j = 0; j < C; ++j)
    if (!matched_col[j]) out.unmatched_cols.push_back(static_cast<int>(j));
  return out;
}

}  // namespace cort
