#pragma once
// The solver unit of CORT: the tracks of one class group and the two-stage cascade that matches
// them to the group's detections. The whole per-frame algorithm is in class_solver.cpp.
//
// A ClassSolver shares nothing with other solvers, which is what lets the Tracker run one per
// worker thread (or, in the DDS service, one per cort-solver process) with identical results.
//
// Frame gaps: frame numbers say how much time passed. When the previous frame this solver stepped
// was p and frame n > p + 1 comes, the n - p - 1 missing frames are stepped first as frames
// without detections (predict, a miss for every track, deletions), so a sequence with missing
// frame numbers gives exactly the tracks of the same sequence with those frames present and
// empty. Tracks deleted inside the gap are reported (Deleted) in frame n's reports. A gap costs at
// most out_patience such steps: by then every track is deleted. A frame number that does not
// increase (n <= p: a repeated frame or a restarted counter) is stepped as the next frame, with
// no gap; a stream that restarts wants fresh tracks, which is its owner's decision (a new solver).

#include <cstdint>
#include <memory>
#include <vector>

#include "cort/assignment/assignment_algorithm.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/assignment/cost_matrix.hpp"
#include "cort/assignment/overlap_index.hpp"
#include "cort/assignment/sparse_assignment.hpp"
#include "cort/tracker/detection.hpp"
#include "cort/tracker/executor.hpp"
#include "cort/tracker/frame_refused.hpp"
#include "cort/tracker/group_solver.hpp"
#include "cort/tracker/group_snapshot.hpp"
#include "cort/tracker/stage_timings.hpp"
#include "cort/track/track.hpp"
#include "cort/tracker/track_report.hpp"
#include "cort/tracker/tracker_config.hpp"

namespace cort {

// The in-process GroupSolver: the Tracker calls it directly (no wrapper on the hot path).
class ClassSolver final : public GroupSolver {
 public:
  // `executor` (optional, must outlive the solver) runs the work items of a large group's sparse
  // stages: candidate rows and connected components. The result is the same without it.
  ClassSolver(ClassGroup group, const TrackerConfig& config, Executor* executor = nullptr);

  // Tracks one frame (GroupSolver::step's contract). `detections` are the indices (ascending)
  // into frame.detections that belong to this group. Returns a report for every track alive
  // after the frame plus those deleted in it or in the gap before it (state Deleted), in
  // ascending local id; local ids start at 1 and are never reused. Throws FrameRefused, before
  // any state changes, when `detections` exceed limits.max_detections, the group's sub-problem
  // limits.max_cost_cells, or a detection's class is not in the group (the Tracker checks whole
  // frames first; this guards a cort-solver's frames, which come from the network). Boxes and
  // scores are the caller's to check (Tracker::step, cort_dds's validate()).
  // After matchFirstStage(frame, detections), step() must get the same frame (its embeddings
  // filled) and the same detections: it skips the half already done.
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override;

  // Lazy re-ID (GroupSolver::matchFirstStage): gap bridging, predict and stage 1 now; returns the
  // detections stage 1 left open (frame-level indices, ascending), which are the only ones whose
  // embeddings stage 2 and births read; none when stage 2 is disabled in this group. Throws
  // step()'s FrameRefused before any state changes.
  const std::vector<int>* matchFirstStage(const Frame& frame, const std::vector<int>& detections) override;
  bool midFrame() const { return mid_frame_; }

  const std::vector<TrackReport>& reports() const { return reports_; }  // of the last step
  const StageTimings& timings() const override { return timings_; }
  const ClassGroup& group() const { return group_; }
  std::size_t trackCount() const override { return tracks_.size(); }
  // Missing frames the last step() stepped without detections before its frame (0: no gap).
  std::int64_t gapFrames() const { return gap_frames_; }

  // Everything this solver carries to its next frame (group_snapshot.hpp). Between frames only:
  // std::logic_error mid-frame (after matchFirstStage).
  GroupSnapshot snapshot() const;
  // Replaces this solver's tracks and counters with `snapshot`'s (taken from a solver of the same
  // group and parameters). std::invalid_argument, naming the track and field, for one that is not
  // consistent (ids not ascending or not below next_local_id, a vote or embedding store of the
  // wrong size, a value that is not finite, a deleted track), and then nothing changed;
  // std::logic_error mid-frame.
  void restore(const GroupSnapshot& snapshot);

 private:
  // Steps the frames between the previous frame and `number` as frames without detections;
  // collects the tracks they delete in gap_deleted_.
  void bridgeGap(std::int64_t number);
  // The two halves of step(): checks, gap, predict and stage 1; then stage 2, recovery, lifecycle.
  void beginFrame(const Frame& frame, const std::vector<int>& detections);
  void endFrame(const Frame& frame);
  // How many work items `count` items make, each at least min_chunk of them: 1 (all on this
  // thread) unless the executor has another thread, and one is idle.
  int chunkCount(int count, int min_chunk) const;
  // Runs body(begin, end) over [0, count) in chunkCount() chunks: as tasks on the executor when
  // there are two or more, else all on this thread. Each item must write only its own state, so
  // the chunking changes nothing.
  template <typename Body>
  void forEachChunk(int count, int min_chunk, const Body& body);
  void predict();
  void matchGeometry(const Frame& frame, const std::vector<int>& detections);
  void matchAppearance(const Frame& frame, const std::vector<int>& detections);
  void recoverWithLowScores(const Frame& frame);
  // Matches track_boxes_ (rows) to detection_boxes_ (cols) on the stage-1 metric under
  // `max_cost`: sparse by overlap when that is exact (sparse on, Jonker-Volgenant, max_cost <= 1),
  // else on the dense matrix.
  Assignment solveBoxes(double max_cost);
  // The admissible pairs of rows x cols into pairs_, sorted by (row, col): for each row (in chunks
  // on the executor when there are many), the columns `candidates` gives and `cost` scores below
  // `max_cost`.
  template <typename Candidates, typename Cost>
  void gatherPairs(int rows, double max_cost, const Candidates& candidates, const Cost& cost);
  void applyMatch(Track& track, const Frame& frame, int detection, MatchStage stage, bool push_embedding = true);
  // Appends detection's embedding to the track's history when the frame has it.
  void pushEmbedding(Track& track, const Frame& frame, int detection);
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
  bool birth_velocity_;
  double init_score_;
  FrameLimits limits_;
  AssignmentKind assignment_kind_;
  std::unique_ptr<AssignmentAlgorithm> assignment_;
  bool sparse_;  // assignment.sparse with Jonker-Volgenant
  Executor* executor_;

  std::vector<Track> tracks_;  // birth order = ascending local id
  std::uint64_t next_local_id_ = 1;
  bool stepped_ = false;           // a frame was stepped: last_frame_ is set
  std::int64_t last_frame_ = 0;    // number of the last frame stepped
  std::int64_t gap_frames_ = 0;
  std::vector<TrackReport> gap_deleted_;  // tracks the gap deleted, ascending local id
  bool mid_frame_ = false;  // matchFirstStage ran: the next step() does only endFrame

  // Per-frame scratch, kept to avoid allocating on the hot path.
  CostMatrix cost_;
  std::vector<Box> track_boxes_, detection_boxes_;  // stage-1 rows and columns
  std::vector<double> birth_vx_, birth_vy_;         // motion.birth_velocity's samples
  std::vector<int> open_tracks_;      // track positions still unmatched
  std::vector<int> open_detections_;  // positions in `detections` still unmatched
  std::vector<int> appearance_cols_;  // positions in open_detections_ whose embedding is there
  std::vector<int> open_frame_detections_;  // matchFirstStage's answer
  std::vector<char> detection_taken_;
  std::vector<int> stage_rows_;
  std::vector<int> high_, low_;  // this frame's detections at or above / below min_score
  OverlapIndex overlap_index_;             // of the columns' boxes, for the sparse stages
  std::vector<double> track_angles_, detection_angles_;  // CIoU aspect angles of the boxes
  std::vector<GatedPair> pairs_;
  std::vector<std::vector<GatedPair>> chunk_pairs_;
  ComponentAssignment components_;
  std::vector<Box> gate_boxes_;            // stage 2's motion gates, one per open track
  EmbeddingMatrix normalized_;  // this frame's detection embeddings, L2-normalised
  std::vector<TrackReport> reports_;
  StageTimings timings_;
};

}  // namespace cort
