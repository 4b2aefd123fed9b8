#pragma once
// The multi-class tracker: splits each frame by class group, runs one ClassSolver per group on
// the worker pool, and merges the groups' tracks into one deterministic, ID-ordered result.
//
// Determinism: solvers share nothing and each writes its own slot, and global track IDs are
// handed out after the parallel phase, group by group in configuration order and, within a group,
// in detection order. The result is the same for any thread count.

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "cort/tracker/worker_pool.hpp"

namespace cort {

struct FrameResult {
  std::int64_t frame = 0;
  // Every track alive after the frame plus those deleted in it, ascending id. Use isReported()
  // to choose the ones a result file should contain.
  std::vector<TrackReport> tracks;
  StageTimings timings;          // summed over the groups
  double match_wall_us = 0.0;    // wall time of the per-group phase (what parallelism shortens)
  double total_us = 0.0;         // the whole step
  int ignored_detections = 0;    // scored below detection.min_score (and recovery.min_score)
};

// Solves one class group's frames; the local one wraps a ClassSolver, a remote one lives in services/.
// step() has ClassSolver::step's contract: `detections` are ascending indices into frame.detections,
// and the result is every track alive after the frame plus those deleted in it, ascending local id.
class GroupSolver {
 public:
  virtual ~GroupSolver() = default;
  // Called for every active group of a frame before any group's step(), with the same arguments:
  // a solver that waits on something outside the process (a remote one sends the frame here and
  // waits for the answer in step()) starts it now, so the groups' waits overlap instead of adding
  // up. In-process solvers do nothing. step() must also work without a preceding submit().
  virtual void submit(const Frame& /*frame*/, const std::vector<int>& /*detections*/) {}
  virtual const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) = 0;
  virtual std::size_t trackCount() const = 0;
  virtual const StageTimings& timings() const = 0;
};

// The in-process GroupSolver: a ClassSolver.
class LocalGroupSolver final : public GroupSolver {
 public:
  LocalGroupSolver(ClassGroup group, const TrackerConfig& config) : solver_(std::move(group), config) {}
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override {
    return solver_.step(frame, detections);
  }
  std::size_t trackCount() const override { return solver_.trackCount(); }
  const StageTimings& timings() const override { return solver_.timings(); }
  const ClassSolver& solver() const { return solver_; }

 private:
  ClassSolver solver_;
};

// Whether a track belongs in the output for this frame under `output` (the tentative and
// dead-reckoned switches). Deleted tracks never do.
bool isReported(const TrackReport& track, const OutputParams& output);

class Tracker {
 public:
  // Throws std::invalid_argument for an invalid configuration (see validate()).
  explicit Tracker(const TrackerConfig& config);

  // Tracks one frame. Throws std::invalid_argument, naming the frame and detection, for a class
  // id outside the configured classes, a NaN or negative box, a non-finite score, or an
  // embedding matrix whose row count differs from the detection count.
  const FrameResult& step(const Frame& frame);

  const TrackerConfig& config() const { return config_; }
  const ClassNames& classes() const { return classes_; }
  const ClassGroups& groups() const { return groups_; }
  int threads() const { return pool_.threads(); }
  std::size_t trackCount() const;

  // Replaces group `group`'s solver (index into groups()), e.g. by a remote one. The group's
  // tracks are NOT carried over: the new solver's local ids get fresh global ids (global ids stay
  // unique). Throws std::out_of_range for a bad index, std::invalid_argument for a null solver.
  void replaceGroupSolver(std::size_t group, std::unique_ptr<GroupSolver> solver);
  // A fresh, empty local solver for group `group` (throws std::out_of_range for a bad index).
  std::unique_ptr<GroupSolver> makeLocalSolver(std::size_t group) const;
  const ClassGroup& group(std::size_t group) const;

 private:
  void validateFrame(const Frame& frame) const;

  TrackerConfig config_;
  ClassNames classes_;
  ClassGroups groups_;
  std::vector<std::unique_ptr<GroupSolver>> solvers_;
  std::vector<double> lowest_scores_;  // per group: lowestSolvedScore() of its parameters
  std::vector<const std::vector<TrackReport>*> reports_;  // per group: of its last step
  WorkerPool pool_;
  std::uint64_t next_id_ = 1;
  // Per group: (local id, global id) of its live tracks, ascending local id. Bounded by the
  // number of live tracks: entries go when their track is deleted.
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> ids_;
  std::vector<std::vector<int>> group_detections_;
  std::vector<int> active_;  // groups with work this frame, ascending
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ids_scratch_;
  FrameResult result_;
};

}  // namespace cort
