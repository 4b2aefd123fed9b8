// The sparse association is exact: on thousands of random scenes of clustered boxes (so that
// components are non-trivial) with continuous, tie-free costs, the overlap index finds exactly the
// overlapping pairs, and the component assignment gives the dense Jonker-Volgenant's matches and
// total gated cost, for every stage-1 metric, on 1, 2 and 8 threads. Through the Tracker, the
// sparse and dense paths give identical tracks (stage 1, recovery, a max_cost > 1 fallback and the
// stage-2 motion gate), for any thread count.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/assignment/cost_matrix.hpp"
#include "cort/assignment/jonker_volgenant.hpp"
#include "cort/assignment/overlap_index.hpp"
#include "cort/assignment/sparse_assignment.hpp"
#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/tracker.hpp"
#include "cort/tracker/worker_pool.hpp"
#include "unit/track_report_checks.hpp"

namespace cort {
namespace {

// Boxes around a few cluster centres: overlapping groups of a few boxes, some isolated ones, some
// zero-area and some that only touch (no positive-area overlap).
std::vector<Box> clusteredBoxes(std::mt19937& rng, int n, int clusters, double width, double height) {
  std::uniform_real_distribution<double> ux(0.0, width), uy(0.0, height), size(5.0, 60.0), jitter(-25.0, 25.0);
  std::vector<std::pair<double, double>> centres;
  for (int c = 0; c < clusters; ++c) centres.emplace_back(ux(rng), uy(rng));
  std::vector<Box> out;
  for (int i = 0; i < n; ++i) {
    const auto& [cx, cy] = centres[static_cast<std::size_t>(rng() % centres.size())];
    const double w = size(rng), h = size(rng);
    Box b = Box::fromCenter(cx + jitter(rng), cy + jitter(rng), w, h);
    if (rng() % 50 == 0) b.x2 = b.x1;  // zero width
    if (rng() % 50 == 0 && !out.empty()) {  // touches the previous box's right edge
      const Box& p = out.back();
      b = {p.x2, p.y1, p.x2 + w, p.y2};
    }
    out.push_back(b);
  }
  return out;
}

std::vector<int> bruteForceOverlaps(const Box& q, const std::vector<Box>& boxes) {
  std::vector<int> out;
  for (std::size_t j = 0; j < boxes.size(); ++j)
    if (overlapsWithArea(q, boxes[j])) out.push_back(static_cast<int>(j));
  return out;
}

TEST(OverlapIndex, FindsExactlyThePairsThatOverlapWithPositiveArea) {
  std::mt19937 rng(7);
  for (int scene = 0; scene < 500; ++scene) {
    const int n = static_cast<int>(rng() % 80), m = static_cast<int>(rng() % 80);
    const auto rows = clusteredBoxes(rng, n, 1 + static_cast<int>(rng() % 8), 400, 300);
    auto cols = clusteredBoxes(rng, m, 1 + static_cast<int>(rng() % 8), 400, 300);
    if (m > 0 && scene % 10 == 0) cols[0] = {-1e6, -1e6, 1e6, 1e6};  // one huge box
    OverlapIndex index;
    index.build(cols);
    for (const Box& q : rows) {
      std::vector<int> got;
      index.query(q, got);
      std::sort(got.begin(), got.end());  // each once, in sweep order
      ASSERT_EQ(got, bruteForceOverlaps(q, cols)) << "scene " << scene;
    }
  }
}

TEST(OverlapIndex, EmptyAndDegenerateSets) {
  OverlapIndex index;
  const std::vector<Box> none;
  index.build(none);
  std::vector<int> got;
  index.query({0, 0, 10, 10}, got);
  EXPECT_TRUE(got.empty());
  const std::vector<Box> same = {{5, 5, 5, 5}, {0, 0, 10, 10}, {0, 0, 10, 10}, {10, 0, 20, 10}};
  index.build(same);
  index.query({0, 0, 10, 10}, got);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<int>{1, 2}));  // the point and the edge-touching box do not count
}

// The gated pairs of the dense matrix, as the sparse stage 1 gathers them.
std::vector<GatedPair> gatedPairs(const CostMatrix& cost, const std::vector<Box>& rows, const std::vector<Box>& cols,
                                  double max_cost) {
  OverlapIndex index;
  index.build(cols);
  std::vector<GatedPair> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<int> found;
    index.query(rows[i], found);
    std::sort(found.begin(), found.end());
    for (int j : found) {
      const double c = cost(static_cast<Eigen::Index>(i), j);
      if (c < max_cost) out.push_back({static_cast<int>(i), j, c});
    }
  }
  return out;
}

TEST(ComponentAssignment, EqualsTheDenseAssignmentOnRandomScenesForEveryMetricAndThreadCount) {
  std::mt19937 rng(11);
  WorkerPool pool2(2), pool8(8);
  Executor* executors[] = {nullptr, &pool2, &pool8};
  int scenes = 0, nontrivial = 0;
  for (BoxMetric metric : {BoxMetric::Iou, BoxMetric::Giou, BoxMetric::Diou, BoxMetric::Ciou}) {
    for (int scene = 0; scene < 750; ++scene) {
      const int n = static_cast<int>(rng() % 70), m = static_cast<int>(rng() % 70);
      const int clusters = 1 + static_cast<int>(rng() % 12);
      const auto rows = clusteredBoxes(rng, n, clusters, 300, 150);
      const auto cols = clusteredBoxes(rng, m, clusters, 300, 150);
      const double max_cost = std::vector<double>{0.3, 0.5, 0.7, 0.9, 1.0}[rng() % 5];
      CostMatrix cost;
      fillBoxCosts(metric, rows, cols, cost);
      JonkerVolgenantAssignment dense;
      const Assignment want = dense.solve(cost, max_cost);
      const auto pairs = gatedPairs(cost, rows, cols, max_cost);
      // Every admissible pair of the dense matrix is among the overlapping ones.
      int admissible = 0;
      for (Eigen::Index i = 0; i < cost.rows(); ++i)
        for (Eigen::Index j = 0; j < cost.cols(); ++j) admissible += cost(i, j) < max_cost;
      ASSERT_EQ(admissible, static_cast<int>(pairs.size()));
      for (Executor* executor : executors) {
        ComponentAssignment sparse;
        // A small task threshold, so that the executors get several tasks.
        const Assignment got = sparse.solve(pairs, n, m, max_cost, executor, 4);
        SCOPED_TRACE(std::string(toString(metric)) + " scene " + std::to_string(scene) + ", " +
                     std::to_string(executor ? executor->threads() : 1) + " threads");
        ASSERT_EQ(got.matches, want.matches);
        ASSERT_NEAR(got.total_cost, want.total_cost, 1e-9);
        ASSERT_EQ(got.unmatched_rows, want.unmatched_rows);
        ASSERT_EQ(got.unmatched_cols, want.unmatched_cols);
        if (executor == nullptr && sparse.largestComponentCells() > 4) ++nontrivial;
      }
      ++scenes;
    }
  }
  EXPECT_EQ(scenes, 3000);
  EXPECT_GT(nontrivial, 800);  // about 900: the scenes exercise components larger than 2 x 2
}

TEST(ComponentAssignment, LargeSparseComponentsEqualTheDenseAssignment) {
  // Banded random pairs: one or a few components of hundreds of rows whose pairs fill a few percent
  // of their cells, which the sparse shortest-path solver takes.
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  WorkerPool pool(2);
  int large = 0;
  for (int scene = 0; scene < 200; ++scene) {
    const int n = 64 + static_cast<int>(rng() % 300), m = 64 + static_cast<int>(rng() % 300);
    const double max_cost = 0.3 + 0.7 * unit(rng);
    const int band = 2 + static_cast<int>(rng() % 6);
    CostMatrix cost = CostMatrix::Constant(n, m, 1.5);
    std::vector<GatedPair> pairs;
    for (int i = 0; i < n; ++i) {
      const int centre = static_cast<int>(static_cast<long long>(i) * m / n);
      for (int j = std::max(0, centre - band); j <= std::min(m - 1, centre + band); ++j) {
        if (unit(rng) < 0.5) continue;
        const double c = max_cost * unit(rng);
        cost(i, j) = c;
        pairs.push_back({i, j, c});
      }
    }
    JonkerVolgenantAssignment dense;
    const Assignment want = dense.solve(cost, max_cost);
    for (Executor* executor : {static_cast<Executor*>(nullptr), static_cast<Executor*>(&pool)}) {
      ComponentAssignment sparse;
      const Assignment got = sparse.solve(pairs, n, m, max_cost, executor, 64);
      SCOPED_TRACE("scene " + std::to_string(scene));
      ASSERT_EQ(got.matches, want.matches);
      ASSERT_NEAR(got.total_cost, want.total_cost, 1e-9);
      if (sparse.largestComponentCells() >= 4096) ++large;
    }
  }
  EXPECT_GT(large, 200);  // most scenes have a component the sparse solver takes
}

TEST(ComponentAssignment, EmptyProblemsAndOnePairComponents) {
  ComponentAssignment sparse;
  const Assignment empty = sparse.solve({}, 0, 0, 0.7, nullptr, 1);
  EXPECT_TRUE(empty.matches.empty());
  EXPECT_EQ(sparse.components(), 0);
  const Assignment none = sparse.solve({}, 2, 3, 0.7, nullptr, 1);
  EXPECT_TRUE(none.matches.empty());
  EXPECT_EQ(none.unmatched_rows, (std::vector<int>{0, 1}));
  EXPECT_EQ(none.unmatched_cols, (std::vector<int>{0, 1, 2}));
  const Assignment ones = sparse.solve({{0, 2, 0.25}, {1, 0, 0.5}}, 2, 3, 0.7, nullptr, 1);
  EXPECT_EQ(ones.matches, (std::vector<std::pair<int, int>>{{0, 2}, {1, 0}}));
  EXPECT_DOUBLE_EQ(ones.total_cost, 0.75);
  EXPECT_EQ(ones.unmatched_cols, (std::vector<int>{1}));
  EXPECT_EQ(sparse.components(), 2);
  // Two rows competing for one column: the cheaper wins.
  const Assignment shared = sparse.solve({{0, 0, 0.6}, {1, 0, 0.2}}, 2, 1, 0.7, nullptr, 1);
  EXPECT_EQ(shared.matches, (std::vector<std::pair<int, int>>{{1, 0}}));
  EXPECT_EQ(sparse.components(), 1);
}

// --- Through the Tracker ---------------------------------------------------------------------

synth::Scene crowdedScene(std::uint32_t seed, int objects, double width, double height) {
  synth::SceneSpec spec;
  spec.objects_per_class = {objects, objects / 2, objects / 3};
  spec.frames = 60;
  spec.width = width;
  spec.height = height;
  spec.occlusion_rate = 0.05;
  spec.seed = seed;
  return synth::generateScene(spec, ClassNames({"Car", "Pedestrian", "Cyclist"}));
}

TrackerConfig trackerConfig(bool sparse, int threads) {
  TrackerConfig c;
  c.classes = {"Car", "Pedestrian", "Cyclist"};
  c.assignment.sparse = sparse;
  c.threads = threads;
  c.parallel_min_pairs = 0;
  return c;
}

testing::RunReports track(const synth::Scene& scene, const TrackerConfig& config, Executor* executor = nullptr) {
  std::unique_ptr<Tracker> tracker =
      executor ? std::make_unique<Tracker>(config, *executor) : std::make_unique<Tracker>(config);
  testing::RunReports out;
  for (const Frame& f : scene.detections.frames) out.push_back(tracker->step(f).tracks);
  return out;
}

void expectSparseEqualsDense(TrackerConfig sparse_config, const synth::Scene& scene) {
  TrackerConfig dense_config = sparse_config;
  dense_config.assignment.sparse = false;
  dense_config.threads = 1;
  const auto want = track(scene, dense_config);
  for (int threads : {1, 2, 8}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    sparse_config.threads = threads;
    testing::expectSameRuns(track(scene, sparse_config), want);
    WorkerPool pool(threads);  // a pool with more threads than groups: intra-group items spread
    testing::expectSameRuns(track(scene, sparse_config, &pool), want);
  }
}

TEST(SparseTracker, GivesTheDenseTracksForEveryMetric) {
  for (BoxMetric metric : {BoxMetric::Iou, BoxMetric::Giou, BoxMetric::Diou, BoxMetric::Ciou}) {
    SCOPED_TRACE(std::string(toString(metric)));
    TrackerConfig c = trackerConfig(true, 1);
    c.stage1.metric = metric;
    expectSparseEqualsDense(c, crowdedScene(3, 40, 640, 360));
  }
}

TEST(SparseTracker, LargeGroupsSplitIntoPoolItemsAndStayIdentical) {
  // 600 cars: candidate rows and components become several work items per group.
  expectSparseEqualsDense(trackerConfig(true, 1), crowdedScene(5, 600, 4000, 2000));
}

TEST(SparseTracker, MaxCostAboveOneFallsBackToDenseAndRecoveryIsSparse) {
  TrackerConfig c = trackerConfig(true, 1);
  c.stage1.max_cost = 1.5;  // pairs without overlap can pass: dense
  expectSparseEqualsDense(c, crowdedScene(8, 30, 640, 360));
  TrackerConfig r = trackerConfig(true, 1);
  r.recovery.enabled = true;
  r.recovery.min_score = 0.1;
  r.min_score = 0.5;
  expectSparseEqualsDense(r, crowdedScene(9, 30, 640, 360));
}

TEST(SparseTracker, MotionGatedStageTwoIsTheSameSparseAndDense) {
  TrackerConfig c = trackerConfig(true, 1);
  c.stage2.motion_gate = 3.0;
  expectSparseEqualsDense(c, crowdedScene(12, 40, 640, 360));
}

TEST(SparseTracker, TheMotionGateRefusesAnAppearanceMatchFarFromThePrediction) {
  // One track born at the left, then, after two frames without it, a detection with the same
  // embedding at the far right: stage 2 matches it without a gate and not with one.
  const auto frame = [](std::int64_t number, std::vector<Box> boxes) {
    Frame f;
    f.number = number;
    for (const Box& b : boxes) f.detections.push_back({0, 0.9f, b});
    f.embeddings = EmbeddingMatrix::Constant(static_cast<Eigen::Index>(boxes.size()), 4, 0.5f);
    return f;
  };
  for (double gate : {0.0, 3.0}) {
    TrackerConfig c;
    c.classes = {"Car"};
    c.lifecycle.in_patience = 0;
    c.stage2.motion_gate = gate;
    Tracker tracker(c);
    tracker.step(frame(1, {{10, 10, 50, 50}}));
    tracker.step(frame(2, {}));
    const FrameResult& r = tracker.step(frame(3, {{900, 10, 940, 50}}));
    const auto matched = std::count_if(r.tracks.begin(), r.tracks.end(),
                                       [](const TrackReport& t) { return t.stage == MatchStage::Appearance; });
    EXPECT_EQ(matched, gate == 0.0 ? 1 : 0) << "gate " << gate;
  }
}

// Counts the batches a Tracker and its solvers hand to the pool (nested ones included). It
// always says a thread is idle (Executor's default), so every work item that can split does.
class CountingExecutor final : public Executor {
 public:
  explicit CountingExecutor(int threads) : pool_(threads) {}
  void run(int count, const std::function<void(int)>& task) override {
    batches_.fetch_add(1, std::memory_order_relaxed);
    pool_.run(count, task);
  }
  int threads() const override { return pool_.threads(); }
  int batches() const { return batches_.load(); }

 private:
  WorkerPool pool_;
  std::atomic<int> batches_{0};
};

TEST(SparseTracker, ALargeGroupsPerTrackLoopsAndStageTwoRowsAreTasksAndStayIdentical) {
  // 300 cars in a KITTI-sized image, with embeddings: predict, the stage-1 and stage-2 updates,
  // the embedding pushes, stage 2's rows (dense, and sparse under a motion gate), the CIoU angles
  // and the misses and reports all split into work items; the tracks stay those of one thread.
  const synth::Scene scene = crowdedScene(21, 300, 1242, 375);
  for (double gate : {0.0, 4.0}) {
    SCOPED_TRACE("motion gate " + std::to_string(gate));
    TrackerConfig c = trackerConfig(true, 1);
    c.stage2.motion_gate = gate;
    const auto want = track(scene, c);
    for (int threads : {2, 8}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      CountingExecutor executor(threads);
      testing::expectSameRuns(track(scene, c, &executor), want);
      // One batch per frame for the groups; the rest are the groups' own work items.
      EXPECT_GT(executor.batches(), 6 * static_cast<int>(scene.detections.frames.size()));
    }
  }
}

}  // namespace
}  // namespace cort
