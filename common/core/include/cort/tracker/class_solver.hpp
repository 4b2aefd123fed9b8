#pragma once
// The solver unit of CORT: the tracks of one class group and the two-stage cascade that matches
// them to the group's detections. The whole per-frame algorithm is in class_solver.cpp.
//
// A ClassSolver shares nothing with other solvers, which is what lets the Tracker run one per
// worker thread (or, in the DDS service, one per cort-solver process) with identical results.

#include <cstdint>
#include <memory>
#include <vector>

#include "cort/assignment/assignment_algorithm.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/assignment/cost_matrix.hpp"
#include "cort/tracker/detection.hpp"
#include "cort/track/track.hpp"
#include "cort/tracker/track_report.hpp"
#include "cort/tracker/tracker_config.hpp"

namespace cort {

// Where one solver's frame time went, in microseconds, and what it matched.
struct StageTimings {
  double predict_us = 0.0;
  double stage1_us = 0.0;   // CIoU costs + assignment
  double stage2_us = 0.0;   // appearance costs + assignment (0 when skipped)
  double lifecycle_us = 0.0;  // updates, misses, deletions, births, reports
  int tracks = 0;           // tracks entering the frame
  int detections = 0;
  int stage1_matches = 0;
  int stage2_matches = 0;
  int recovery_matches = 0;

  double total_us() const { return predict_us + stage1_us + stage2_us + lifecycle_us; }
  StageTimings& operator+=(const StageTimings& o);
};

class ClassSolver {
 public:
  ClassSolver(ClassGroup group, const TrackerConfig& config);

  // Tracks one frame. `detections` are the indices (ascending) into frame.detections that belong
  // to this group. Returns a report for every track alive after the frame plus those deleted in
  // it (state Deleted), in ascending local id; local ids start at 1 and are never reused.
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections);

  const std::vector<TrackReport>& reports() const { return reports_; }  // of the last step
  const StageTimings& timings() const { return timings_; }
  const ClassGroup& group() const { return group_; }
  std::size_t trackCount() const { return tracks_.size(); }

 private:
  void predict();
  void matchGeometry(const Frame& frame, const std::vector<int>& detections);
  void matchAppearance(const Frame& frame, const std::vector<int>& detections);
  void recoverWithLowScores(const Frame& frame);
  void applyMatch(Track& track, const Frame& frame, int detection, MatchStage stage);
  void finishFrame(const Frame& frame, const std::vector<int>& detections);
  TrackReport report(const Track& track) const;
  std::size_t positionInGroup(ClassId id) const;

  ClassGroup group_;
  std::vector<ClassId> position_of_class_;  // ClassId -> position in group_.classes (or -1)
  StageOneParams stage1_;
  StageTwoParams stage2_;
  LifecycleParams lifecycle_;
  MotionNoise motion_;
  OutputParams output_;
  RecoveryParams recovery_;
  double min_score_;
  bool reupdate_;
  double init_score_;
  std::unique_ptr<AssignmentAlgorithm> assignment_;

  std::vector<Track> tracks_;  // birth order = ascending local id
  std::uint64_t next_local_id_ = 1;

  // Per-frame scratch, kept to avoid allocating on the hot path.
  CostMatrix cost_;
  std::vector<Box> track_boxes_, detection_boxes_;  // stage-1 rows and columns
  std::vector<int> open_tracks_;      // track positions still unmatched
  std::vector<int> open_detections_;  // positions in `detections` still unmatched
  std::vector<char> detection_taken_;
  std::vector<int> stage_rows_;
  std::vector<int> high_, low_;  // this frame's detections at or above / below min_score
  EmbeddingMatrix normalized_;  // this frame's detection embeddings, L2-normalised
  std::vector<TrackReport> reports_;
  StageTimings timings_;
};

}  // namespace cort
