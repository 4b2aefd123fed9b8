#include "cort/assignment/assignment_algorithm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cort/assignment/cost_matrix.hpp"
#include "cort/assignment/hungarian.hpp"
#include "cort/assignment/jonker_volgenant.hpp"

namespace cort {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-9;

// ---------------------------------------------------------------------------------------------
// Exhaustive references.

// Minimum total cost over all injective maps of the smaller side into the larger one.
class BruteForceAssignment {
 public:
  explicit BruteForceAssignment(const CostMatrix& cost)
      : cost_(cost.rows() <= cost.cols() ? CostMatrix(cost) : CostMatrix(cost.transpose())),
        used_(static_cast<std::size_t>(cost_.cols()), false) {}

  double optimum() {
    best_ = kInf;
    visit(0, 0.0);
    return best_;
  }

 private:
  void visit(Eigen::Index row, double partial) {
    if (row == cost_.rows()) {
      best_ = std::min(best_, partial);
      return;
    }
    for (Eigen::Index j = 0; j < cost_.cols(); ++j) {
      if (used_[j]) continue;
      used_[j] = true;
      visit(row + 1, partial + cost_(row, j));
      used_[j] = false;
    }
  }

  CostMatrix cost_;
  std::vector<bool> used_;
  double best_ = kInf;
};

double bruteForceOptimum(const CostMatrix& cost) { return BruteForceAssignment(cost).optimum(); }

// Optimal gated partial matching: min over matchings of sum(cost - max_cost) over admissible
// pairs, by dynamic programming over the set of used columns, one row at a time (each row either
// unmatched or matched to a free admissible column).
double gatedOptimum(const CostMatrix& cost, double max_cost) {
  const int rows = static_cast<int>(cost.rows());
  const int cols = static_cast<int>(cost.cols());
  const std::size_t masks = std::size_t{1} << cols;
  std::vector<double> best(masks, kInf), next(masks);
  best[0] = 0.0;
  for (int i = 0; i < rows; ++i) {
    next = best;  // row i unmatched
    for (std::size_t mask = 0; mask < masks; ++mask) {
      if (best[mask] == kInf) continue;
      for (int j = 0; j < cols; ++j) {
        if ((mask >> j) & 1U || !(cost(i, j) < max_cost)) continue;
        const std::size_t to = mask | (std::size_t{1} << j);
        next[to] = std::min(next[to], best[mask] + cost(i, j) - max_cost);
      }
    }
    best.swap(next);
  }
  return *std::min_element(best.begin(), best.end());
}

// ---------------------------------------------------------------------------------------------
// Invariants every result must satisfy.

double gatedObjective(const CostMatrix& cost, const Assignment& a, double max_cost) {
  double sum = 0.0;
  for (const auto& [r, c] : a.matches) sum += cost(r, c) - max_cost;
  return sum;
}

// Matches sorted by row, unmatched lists ascending, every row and column exactly once, every pair
// admissible, total_cost the sum of the matched costs.
void expectWellFormed(const CostMatrix& cost, const Assignment& a, double max_cost) {
  const auto rows = static_cast<std::size_t>(cost.rows());
  const auto cols = static_cast<std::size_t>(cost.cols());
  std::vector<int> row_seen(rows, 0), col_seen(cols, 0);
  double total = 0.0;
  for (std::size_t k = 0; k < a.matches.size(); ++k) {
    const auto [r, c] = a.matches[k];
    ASSERT_GE(r, 0);
    ASSERT_LT(static_cast<std::size_t>(r), rows);
    ASSERT_GE(c, 0);
    ASSERT_LT(static_cast<std::size_t>(c), cols);
    if (k > 0) {
      EXPECT_LT(a.matches[k - 1].first, r) << "matches not sorted by row";
    }
    EXPECT_LT(cost(r, c), max_cost) << "inadmissible pair (" << r << ", " << c << ")";
    ++row_seen[r];
    ++col_seen[c];
    total += cost(r, c);
  }
  EXPECT_TRUE(std::is_sorted(a.unmatched_rows.begin(), a.unmatched_rows.end()));
  EXPECT_TRUE(std::is_sorted(a.unmatched_cols.begin(), a.unmatched_cols.end()));
  for (int r : a.unmatched_rows) {
    ASSERT_GE(r, 0);
    ASSERT_LT(static_cast<std::size_t>(r), rows);
    ++row_seen[r];
  }
  for (int c : a.unmatched_cols) {
    ASSERT_GE(c, 0);
    ASSERT_LT(static_cast<std::size_t>(c), cols);
    ++col_seen[c];
  }
  for (std::size_t r = 0; r < rows; ++r) EXPECT_EQ(row_seen[r], 1) << "row " << r;
  for (std::size_t c = 0; c < cols; ++c) EXPECT_EQ(col_seen[c], 1) << "col " << c;
  EXPECT_NEAR(a.total_cost, total, kTol);
}

void expectComplete(const CostMatrix& cost, const Assignment& a) {
  EXPECT_EQ(a.matches.size(), static_cast<std::size_t>(std::min(cost.rows(), cost.cols())));
}

// ---------------------------------------------------------------------------------------------
// Random problems.

enum class CostKind { Uniform, SmallIntegers, Signed };

CostMatrix randomCosts(std::mt19937& rng, int rows, int cols, CostKind kind) {
  CostMatrix cost(rows, cols);
  std::uniform_real_distribution<double> uniform(0.0, 2.0);
  std::uniform_real_distribution<double> signed_uniform(-2.0, 2.0);
  std::uniform_int_distribution<int> small(0, 3);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      switch (kind) {
        case CostKind::Uniform:
          cost(i, j) = uniform(rng);
          break;
        case CostKind::SmallIntegers:
          cost(i, j) = small(rng);
          break;
        case CostKind::Signed:
          cost(i, j) = signed_uniform(rng);
          break;
      }
    }
  }
  return cost;
}

struct RandomProblem {
  CostMatrix cost;
  CostKind kind;
};

// Sizes 0..8 x 0..8; two in five problems use integer costs so that ties are common.
RandomProblem randomProblem(std::mt19937& rng) {
  std::uniform_int_distribution<int> size(0, 8);
  std::uniform_int_distribution<int> pick(0, 9);
  const int rows = size(rng);
  const int cols = size(rng);
  const int p = pick(rng);
  const CostKind kind = p < 5   ? CostKind::Uniform
                        : p < 9 ? CostKind::SmallIntegers
                                : CostKind::Signed;
  return {randomCosts(rng, rows, cols, kind), kind};
}

// Uniform thresholds for real costs; for integer costs, often exactly an integer so that
// cost == max_cost (inadmissible) actually happens.
double randomGate(std::mt19937& rng, CostKind kind) {
  if (kind == CostKind::SmallIntegers && rng() % 2 == 0) {
    return static_cast<double>(std::uniform_int_distribution<int>(0, 4)(rng));
  }
  const double lo = kind == CostKind::Signed ? -2.5 : -0.5;
  return std::uniform_real_distribution<double>(lo, 2.5)(rng);
}

std::string describe(const CostMatrix& cost) {
  std::ostringstream out;
  out << cost.rows() << "x" << cost.cols() << "\n" << cost;
  return out.str();
}

constexpr int kRandomTrials = 3000;

// ---------------------------------------------------------------------------------------------
// Jonker–Volgenant against the references.

// Both solvers, ungated: the optimal complete assignment of the smaller side.
template <typename Solver>
class UngatedOptimality : public ::testing::Test {};
using BothSolvers = ::testing::Types<JonkerVolgenantAssignment, HungarianAssignment>;
TYPED_TEST_SUITE(UngatedOptimality, BothSolvers);

TYPED_TEST(UngatedOptimality, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(20240601);
  TypeParam solver;
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const RandomProblem problem = randomProblem(rng);
    const Assignment a = solver.solve(problem.cost, kInf);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + describe(problem.cost));
    expectWellFormed(problem.cost, a, kInf);
    expectComplete(problem.cost, a);
    ASSERT_NEAR(a.total_cost, bruteForceOptimum(problem.cost), kTol);
  }
}


TEST(JonkerVolgenantTest, GatedMatchesExhaustiveOptimumOnRandomMatrices) {
  std::mt19937 rng(777);
  JonkerVolgenantAssignment solver;
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const RandomProblem problem = randomProblem(rng);
    const double gate = randomGate(rng, problem.kind);
    const Assignment a = solver.solve(problem.cost, gate);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", gate " + std::to_string(gate) + ": " +
                 describe(problem.cost));
    expectWellFormed(problem.cost, a, gate);
    ASSERT_NEAR(gatedObjective(problem.cost, a, gate), gatedOptimum(problem.cost, gate), kTol);
  }
}

// Beyond brute-force sizes: the gated optimum is the complete assignment of min(cost - gate, 0),
// which the (independently implemented) Hungarian solver can compute.
TEST(JonkerVolgenantTest, AgreesWithHungarianOnLargerMatrices) {
  std::mt19937 rng(4242);
  JonkerVolgenantAssignment jv;
  HungarianAssignment hungarian;
  std::uniform_int_distribution<int> size(1, 60);
  for (int trial = 0; trial < 60; ++trial) {
    const CostMatrix cost = randomCosts(
        rng, size(rng), size(rng), trial % 3 == 0 ? CostKind::SmallIntegers : CostKind::Uniform);
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Assignment ungated = jv.solve(cost, kInf);
    expectWellFormed(cost, ungated, kInf);
    expectComplete(cost, ungated);
    EXPECT_NEAR(ungated.total_cost, hungarian.solve(cost, kInf).total_cost, kTol);

    const double gate = randomGate(rng, CostKind::Uniform);
    const Assignment gated = jv.solve(cost, gate);
    expectWellFormed(cost, gated, gate);
    const CostMatrix shifted = (cost.array() - gate).min(0.0).matrix();
    EXPECT_NEAR(gatedObjective(cost, gated, gate), hungarian.solve(shifted, kInf).total_cost, kTol);
  }
}

TEST(JonkerVolgenantTest, IsDeterministic) {
  std::mt19937 rng(99);
  const CostMatrix cost = randomCosts(rng, 12, 9, CostKind::SmallIntegers);
  JonkerVolgenantAssignment first, second;
  const Assignment a = first.solve(cost, 2.0);
  const Assignment b = second.solve(cost, 2.0);
  EXPECT_EQ(a.matches, b.matches);
  EXPECT_EQ(a.unmatched_rows, b.unmatched_rows);
  EXPECT_EQ(a.unmatched_cols, b.unmatched_cols);
  EXPECT_EQ(a.total_cost, b.total_cost);
}

// The gated optimum may prefer two cheap-enough pairs over one cheaper pair.
TEST(JonkerVolgenantTest, GatePrefersMoreAdmissibleMatches) {
  CostMatrix cost(2, 2);
  // clang-format off
  cost << 0.1, 0.5,
          0.5, 9.0;
  // clang-format on
  const Assignment a = JonkerVolgenantAssignment().solve(cost, 1.0);
  const std::vector<std::pair<int, int>> expected = {{0, 1}, {1, 0}};
  EXPECT_EQ(a.matches, expected);
  EXPECT_NEAR(a.total_cost, 1.0, kTol);
}

// ---------------------------------------------------------------------------------------------
// Hungarian against the references.


TEST(HungarianTest, GatedIsUngatedOptimumFilteredByGate) {
  std::mt19937 rng(2718);
  HungarianAssignment solver;
  for (int trial = 0; trial < kRandomTrials; ++trial) {
    const RandomProblem problem = randomProblem(rng);
    const double gate = randomGate(rng, problem.kind);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", gate " + std::to_string(gate) + ": " +
                 describe(problem.cost));
    const Assignment full = solver.solve(problem.cost, kInf);
    ASSERT_NEAR(full.total_cost, bruteForceOptimum(problem.cost), kTol);

    const Assignment gated = solver.solve(problem.cost, gate);
    expectWellFormed(problem.cost, gated, gate);
    std::vector<std::pair<int, int>> expected;
    for (const auto& [r, c] : full.matches) {
      if (problem.cost(r, c) < gate) expected.emplace_back(r, c);
    }
    ASSERT_EQ(gated.matches, expected);
  }
}

// Assign first, gate after: unlike the gated JV optimum, Hungarian keeps only what the ungated
// optimum chose.
TEST(HungarianTest, GatesAfterAssigning) {
  CostMatrix cost(2, 2);
  // clang-format off
  cost << 0.1, 0.5,
          0.5, 9.0;
  // clang-format on
  // Ungated optimum is {(0,1),(1,0)} at 1.0 vs 9.1; gating at 0.4 drops both.
  const Assignment a = HungarianAssignment().solve(cost, 0.4);
  EXPECT_TRUE(a.matches.empty());
  EXPECT_EQ(a.unmatched_rows, (std::vector<int>{0, 1}));
  EXPECT_EQ(a.unmatched_cols, (std::vector<int>{0, 1}));
  // JV's gated optimum still finds the one admissible pair.
  const Assignment jv = JonkerVolgenantAssignment().solve(cost, 0.4);
  EXPECT_EQ(jv.matches, (std::vector<std::pair<int, int>>{{0, 0}}));
}

TEST(HungarianTest, PaddingLeavesExactlyTheSurplusUnmatched) {
  CostMatrix wide(2, 3);
  // clang-format off
  wide << 5.0, 1.0, 7.0,
          2.0, 6.0, 4.0;
  // clang-format on
  const Assignment a = HungarianAssignment(1.0).solve(wide, kInf);
  EXPECT_EQ(a.matches, (std::vector<std::pair<int, int>>{{0, 1}, {1, 0}}));
  EXPECT_TRUE(a.unmatched_rows.empty());
  EXPECT_EQ(a.unmatched_cols, (std::vector<int>{2}));
  EXPECT_NEAR(a.total_cost, 3.0, kTol);

  const CostMatrix tall = wide.transpose();
  const Assignment b = HungarianAssignment(1.0).solve(tall, kInf);
  EXPECT_EQ(b.matches, (std::vector<std::pair<int, int>>{{0, 1}, {1, 0}}));
  EXPECT_EQ(b.unmatched_rows, (std::vector<int>{2}));
  EXPECT_TRUE(b.unmatched_cols.empty());
  EXPECT_NEAR(b.total_cost, 3.0, kTol);
}

TEST(HungarianTest, ResultDoesNotDependOnDummyMargin) {
  std::mt19937 rng(5);
  const CostMatrix cost = randomCosts(rng, 5, 9, CostKind::Uniform);
  const Assignment a = HungarianAssignment(1e-6).solve(cost, kInf);
  const Assignment b = HungarianAssignment(1000.0).solve(cost, kInf);
  EXPECT_NEAR(a.total_cost, b.total_cost, kTol);
  EXPECT_EQ(a.unmatched_cols.size(), 4U);
  EXPECT_EQ(b.unmatched_cols.size(), 4U);
}

TEST(HungarianTest, RejectsNonPositiveOrNonFiniteMargin) {
  EXPECT_THROW(HungarianAssignment{0.0}, std::invalid_argument);
  EXPECT_THROW(HungarianAssignment{-1.0}, std::invalid_argument);
  EXPECT_THROW(HungarianAssignment{kInf}, std::invalid_argument);
  EXPECT_THROW(HungarianAssignment{std::nan("")}, std::invalid_argument);
  EXPECT_NO_THROW(HungarianAssignment{0.5});
  EXPECT_THROW(makeAssignmentAlgorithm(AssignmentKind::Hungarian, 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Behaviour both solvers share.

class BothSolversTest : public ::testing::TestWithParam<AssignmentKind> {
 protected:
  std::unique_ptr<AssignmentAlgorithm> solver_ = makeAssignmentAlgorithm(GetParam());
};

TEST_P(BothSolversTest, EmptyMatrices) {
  const Assignment none = solver_->solve(CostMatrix(0, 0), kInf);
  EXPECT_TRUE(none.matches.empty());
  EXPECT_TRUE(none.unmatched_rows.empty());
  EXPECT_TRUE(none.unmatched_cols.empty());
  EXPECT_EQ(none.total_cost, 0.0);

  const Assignment no_rows = solver_->solve(CostMatrix(0, 5), kInf);
  EXPECT_TRUE(no_rows.matches.empty());
  EXPECT_TRUE(no_rows.unmatched_rows.empty());
  EXPECT_EQ(no_rows.unmatched_cols, (std::vector<int>{0, 1, 2, 3, 4}));

  const Assignment no_cols = solver_->solve(CostMatrix(5, 0), 1.0);
  EXPECT_TRUE(no_cols.matches.empty());
  EXPECT_EQ(no_cols.unmatched_rows, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(no_cols.unmatched_cols.empty());
  EXPECT_EQ(no_cols.total_cost, 0.0);
}

TEST_P(BothSolversTest, EverythingGated) {
  const CostMatrix cost = CostMatrix::Constant(3, 4, 1.0);
  for (double gate : {1.0, 0.5, -kInf}) {
    const Assignment a = solver_->solve(cost, gate);
    EXPECT_TRUE(a.matches.empty()) << "gate " << gate;
    EXPECT_EQ(a.unmatched_rows, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(a.unmatched_cols, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(a.total_cost, 0.0);
  }
}

TEST_P(BothSolversTest, GateIsStrict) {
  CostMatrix cost(2, 2);
  // clang-format off
  cost << 1.0, 3.0,
          3.0, 2.0;
  // clang-format on
  const Assignment a = solver_->solve(cost, 2.0);
  EXPECT_EQ(a.matches, (std::vector<std::pair<int, int>>{{0, 0}}));
  EXPECT_EQ(a.unmatched_rows, (std::vector<int>{1}));
  EXPECT_EQ(a.unmatched_cols, (std::vector<int>{1}));
  EXPECT_EQ(a.total_cost, 1.0);
}

TEST_P(BothSolversTest, AllCostsEqual) {
  for (const auto& [rows, cols] : {std::pair{4, 4}, std::pair{3, 6}, std::pair{6, 3}}) {
    const CostMatrix cost = CostMatrix::Constant(rows, cols, 0.25);
    const Assignment a = solver_->solve(cost, kInf);
    expectWellFormed(cost, a, kInf);
    expectComplete(cost, a);
    EXPECT_NEAR(a.total_cost, 0.25 * std::min(rows, cols), kTol);
  }
}

TEST_P(BothSolversTest, SingleElement) {
  CostMatrix cost(1, 1);
  cost << 0.7;
  const Assignment a = solver_->solve(cost, kInf);
  EXPECT_EQ(a.matches, (std::vector<std::pair<int, int>>{{0, 0}}));
  EXPECT_EQ(a.total_cost, 0.7);
  const Assignment gated = solver_->solve(cost, 0.7);
  EXPECT_TRUE(gated.matches.empty());
  EXPECT_EQ(gated.unmatched_rows, (std::vector<int>{0}));
  EXPECT_EQ(gated.unmatched_cols, (std::vector<int>{0}));
}

TEST_P(BothSolversTest, PermutedIdentity) {
  // Zero on a known permutation, one elsewhere: that permutation is the unique optimum.
  const std::vector<int> perm = {3, 0, 4, 1, 2};
  CostMatrix cost = CostMatrix::Ones(5, 5);
  for (int i = 0; i < 5; ++i) cost(i, perm[i]) = 0.0;
  const Assignment a = solver_->solve(cost, kInf);
  ASSERT_EQ(a.matches.size(), 5U);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a.matches[i], std::make_pair(i, perm[i]));
  EXPECT_EQ(a.total_cost, 0.0);

  // The transposed problem has the inverse permutation as its optimum.
  const CostMatrix transposed = cost.transpose();
  const Assignment t = solver_->solve(transposed, 0.5);
  ASSERT_EQ(t.matches.size(), 5U);
  for (const auto& [r, c] : t.matches) EXPECT_EQ(perm[c], r);
}

TEST_P(BothSolversTest, HandComputedThreeByThree) {
  // Row minima (1, 0, 2) all sit in column 1, so greedy fails; the optimum is
  // (0,1) + (1,0) + (2,2) = 1 + 2 + 2 = 5 (the other five permutations cost 6 to 11).
  CostMatrix cost(3, 3);
  // clang-format off
  cost << 4.0, 1.0, 3.0,
          2.0, 0.0, 5.0,
          3.0, 2.0, 2.0;
  // clang-format on
  const Assignment a = solver_->solve(cost, kInf);
  EXPECT_EQ(a.matches, (std::vector<std::pair<int, int>>{{0, 1}, {1, 0}, {2, 2}}));
  EXPECT_TRUE(a.unmatched_rows.empty());
  EXPECT_TRUE(a.unmatched_cols.empty());
  EXPECT_EQ(a.total_cost, 5.0);
  EXPECT_EQ(bruteForceOptimum(cost), 5.0);
}

TEST_P(BothSolversTest, RejectsNonFiniteCosts) {
  struct Case {
    double value;
    const char* message;
  };
  for (const Case& bad :
       {Case{std::nan(""), "cost(2, 3) is NaN"}, Case{kInf, "cost(2, 3) is infinite"},
        Case{-kInf, "cost(2, 3) is infinite"}}) {
    CostMatrix cost = CostMatrix::Zero(4, 5);
    cost(2, 3) = bad.value;
    try {
      solver_->solve(cost, kInf);
      ADD_FAILURE() << "no exception for " << bad.value;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad.message), std::string::npos) << e.what();
    }
  }
}

TEST_P(BothSolversTest, RejectsNanGate) {
  EXPECT_THROW(solver_->solve(CostMatrix::Zero(2, 2), std::nan("")), std::invalid_argument);
}

TEST_P(BothSolversTest, ScratchReuseDoesNotLeakBetweenCalls) {
  std::mt19937 rng(8080);
  const CostMatrix big = randomCosts(rng, 40, 55, CostKind::Uniform);
  const CostMatrix tall = randomCosts(rng, 30, 12, CostKind::SmallIntegers);
  const CostMatrix small = randomCosts(rng, 3, 2, CostKind::Uniform);
  for (double gate : {kInf, 0.6}) {
    const Assignment first = solver_->solve(big, gate);
    const Assignment tall_first = solver_->solve(tall, gate);
    const Assignment small_result = solver_->solve(small, gate);
    const Assignment again = solver_->solve(big, gate);
    const Assignment tall_again = solver_->solve(tall, gate);
    EXPECT_EQ(first.matches, again.matches);
    EXPECT_EQ(first.unmatched_rows, again.unmatched_rows);
    EXPECT_EQ(first.unmatched_cols, again.unmatched_cols);
    EXPECT_EQ(first.total_cost, again.total_cost);
    EXPECT_EQ(tall_first.matches, tall_again.matches);

    // A fresh solver on the small problem agrees with the warmed-up one.
    const Assignment fresh = makeAssignmentAlgorithm(GetParam())->solve(small, gate);
    EXPECT_EQ(small_result.matches, fresh.matches);
    EXPECT_EQ(small_result.unmatched_cols, fresh.unmatched_cols);
    EXPECT_EQ(small_result.total_cost, fresh.total_cost);
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, BothSolversTest,
                         ::testing::Values(AssignmentKind::JonkerVolgenant, AssignmentKind::Hungarian),
                         [](const ::testing::TestParamInfo<AssignmentKind>& info) {
                           return info.param == AssignmentKind::JonkerVolgenant ? "JonkerVolgenant"
                                                                            : "Hungarian";
                         });

TEST(MakeAssignmentSolverTest, BuildsTheRequestedSolver) {
  EXPECT_EQ(makeAssignmentAlgorithm(AssignmentKind::JonkerVolgenant)->name(), "jonker-volgenant");
  EXPECT_EQ(makeAssignmentAlgorithm(AssignmentKind::Hungarian, 2.0)->name(), "hungarian");
}

TEST(RequireFiniteCostsTest, NamesTheFirstBadEntry) {
  CostMatrix cost = CostMatrix::Zero(3, 3);
  EXPECT_NO_THROW(requireFiniteCosts(cost));
  cost(0, 1) = kInf;
  cost(2, 0) = std::nan("");
  try {
    requireFiniteCosts(cost);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cost(0, 1) is infinite");
  }
}

}  // namespace
}  // namespace cort
