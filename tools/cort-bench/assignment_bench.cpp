// Jonker–Volgenant against the padded Hungarian baseline on random, ungated problems: square
// n x n, and wide n x 2n, where the Hungarian solver pays for n dummy rows.

#include <benchmark/benchmark.h>

#include <cstddef>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cort/assignment/cost_matrix.hpp"
#include "cort/assignment/hungarian.hpp"
#include "cort/assignment/jonker_volgenant.hpp"

namespace cort {
namespace {

// Several matrices per size so that the timing is not one lucky (or unlucky) instance.
constexpr std::size_t kMatricesPerSize = 8;

std::vector<CostMatrix> randomMatrices(int rows, int cols) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(rows * 1000 + cols));
  std::uniform_real_distribution<double> cost(0.0, 2.0);  // the paper's 1 - CIoU range
  std::vector<CostMatrix> matrices(kMatricesPerSize, CostMatrix(rows, cols));
  for (CostMatrix& m : matrices) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = cost(rng);
    }
  }
  return matrices;
}

template <typename Solver>
void solveRandom(benchmark::State& state, int rows, int cols) {
  const std::vector<CostMatrix> matrices = randomMatrices(rows, cols);
  Solver solver;
  const double no_gate = std::numeric_limits<double>::infinity();
  std::size_t next = 0;
  for (auto _ : state) {
    Assignment result = solver.solve(matrices[next], no_gate);
    benchmark::DoNotOptimize(result);
    next = (next + 1) % matrices.size();
  }
  state.SetItemsProcessed(state.iterations());  // items = solved problems
  state.SetLabel(std::to_string(rows) + "x" + std::to_string(cols));
}

template <typename Solver>
void BM_Square(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  solveRandom<Solver>(state, n, n);
}

template <typename Solver>
void BM_Wide(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  solveRandom<Solver>(state, n, 2 * n);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {4, 8, 16, 32, 64, 128}) b->Arg(n);
}

BENCHMARK_TEMPLATE(BM_Square, JonkerVolgenantAssignment)->Apply(sizes);
BENCHMARK_TEMPLATE(BM_Square, HungarianAssignment)->Apply(sizes);
BENCHMARK_TEMPLATE(BM_Wide, JonkerVolgenantAssignment)->Apply(sizes);
BENCHMARK_TEMPLATE(BM_Wide, HungarianAssignment)->Apply(sizes);

}  // namespace
}  // namespace cort
