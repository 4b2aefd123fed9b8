#pragma once
// The multi-class tracker: splits each frame by class group, runs one GroupSolver per group (a
// ClassSolver, or a FailoverSolver in front of a remote one) on an Executor, and merges the
// groups' tracks into one deterministic, ID-ordered result.
//
// Determinism: solvers share nothing and each writes its own slot, and global track IDs are
// handed out after the parallel phase, group by group in configuration order and, within a group,
// in detection order. The result is the same for any thread count and any executor.
//
// Track ids: only the Tracker hands out global ids, from its per-group local -> global map. When
// a group's backend is replaced (replaceGroupSolver, or a solver whose replaced() says it switched
// backend in this step), the old backend's tracks are reported Deleted and the group's map is
// forgotten, so the new backend's local ids, even when they restart at 1, get fresh global ids:
// global ids stay unique and are never reused.

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/executor.hpp"
#include "cort/tracker/frame_refused.hpp"
#include "cort/tracker/group_solver.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "cort/tracker/worker_pool.hpp"

namespace cort {

struct FrameResult {
  std::int64_t frame = 0;
  // Every track alive after the frame plus those deleted in it (or in the frame gap before it,
  // or with a replaced group solver), ascending id. Use isReported() to choose the ones a result
  // file should contain.
  std::vector<TrackReport> tracks;
  StageTimings timings;          // summed over the groups
  double match_wall_us = 0.0;    // wall time of the per-group phase (what parallelism shortens)
  double total_us = 0.0;         // the whole step
  int ignored_detections = 0;    // scored below detection.min_score (and recovery.min_score)
  // Embedding rows step() treated as absent after prepare() because they were invalid (NaN or
  // infinite values; every row when the row count was wrong). Always 0 without prepare().
  int invalid_embeddings = 0;
};

// Which embeddings Tracker::prepare asks for.
enum class EmbeddingNeed {
  Unmatched,  // the detections stage 1 left open (all of a group that cannot split its step)
  All,        // every detection a solver gets: matched tracks refresh their appearance history
};

// Whether a track belongs in the output for this frame under `output` (the tentative and
// dead-reckoned switches). Deleted tracks never do.
bool isReported(const TrackReport& track, const OutputParams& output);

class Tracker {
 public:
  // Throws std::invalid_argument for an invalid configuration (see validate()). Runs the groups
  // on a pool of its own (config.threads, at most one thread per group or per core, whichever is more).
  explicit Tracker(const TrackerConfig& config);
  // The same on a shared executor (config.threads is then the executor's business), which must
  // outlive the Tracker. Several Trackers may use one executor, also from inside its tasks.
  Tracker(const TrackerConfig& config, Executor& executor);

  // Tracks one frame. Throws FrameRefused (a std::invalid_argument; frame_refused.hpp), naming
  // the frame and detection, for a class id outside the configured classes, a box box_check.hpp
  // refuses (NaN, infinite, beyond ±kMaxBoxCoordinate, negative extent), a non-finite score, an
  // embedding matrix whose row count differs from the detection count or that holds a NaN or
  // infinite value, more detections than limits.max_detections, or a class group whose
  // sub-problem exceeds limits.max_cost_cells. A refused frame changes nothing: the tracks, the
  // ids and the last FrameResult stay as they were.
  //
  // Lazy re-ID splits the step in two. prepare(frame) validates and refuses the frame as step()
  // does, except its embeddings (a refused frame changes nothing), and runs, per group, gap
  // bridging, predict and stage 1; it returns the frame-level detection indices (ascending)
  // whose embeddings the rest of the frame can use (none of a group whose stage 2 is off), valid until the next prepare() or step().
  // The caller then fills those rows of frame.embeddings (frame.embedded marks which rows are
  // there; an unfilled row is never read) and calls step(frame) with the same frame, which
  // finishes it. After prepare(), step() refuses nothing: an invalid present row (NaN or
  // infinite) or a mask or row count that does not fit the detections makes those rows absent,
  // counted in FrameResult::invalid_embeddings. step() with another frame number than the
  // prepared one is a programming error (std::logic_error, nothing changed). With every row
  // present, prepare() + step() gives exactly step()'s tracks.
  const std::vector<int>& prepare(const Frame& frame, EmbeddingNeed need = EmbeddingNeed::Unmatched);
  const FrameResult& step(const Frame& frame);
  bool prepared() const { return prepared_; }

  // Pipelining, for remote groups: submit() starts a frame (validates it, splits it by group and
  // submits it to the groups' solvers: a remote one sends it), and collect() finishes the oldest
  // frame started (steps its groups, merges, hands out ids) and returns its result, so frames
  // N+1.. travel to the remote solvers while frame N's answers are on their way, and results come
  // out in frame order. The tracks are exactly step()'s, frame by frame, at any depth.
  //
  // submit() throws FrameRefused as step() does (nothing changes), and returns false without
  // taking the frame when maxInFlight() frames are in flight, or when the frame's limits check
  // needs the exact track counts the frames in flight will leave (limits.max_cost_cells): then
  // collect() and submit it again. With nothing in flight it always takes a valid frame. The
  // frame must stay alive and unchanged until collect() has returned its result. collect() with
  // nothing in flight is a programming error (std::logic_error); its result is valid until the
  // next submit(), collect(), prepare() or step(). step() is submit() + collect(); it, prepare()
  // and replaceGroupSolver() need nothing in flight (std::logic_error otherwise).
  bool submit(const Frame& frame);
  const FrameResult& collect();
  std::size_t inFlight() const { return in_flight_.size(); }
  std::size_t maxInFlight() const { return max_in_flight_; }
  // The depth: at least 1 (the default; then submit() + collect() is step()), at most
  // kMaxInFlight (std::invalid_argument otherwise). Memory in flight: the group split of that many
  // frames (the frames themselves are the caller's).
  void setMaxInFlight(std::size_t depth);
  static constexpr std::size_t kMaxInFlight = 64;

  const TrackerConfig& config() const { return config_; }
  const ClassNames& classes() const { return classes_; }
  const ClassGroups& groups() const { return groups_; }
  int threads() const { return executor_->threads(); }
  std::size_t trackCount() const;

  // Replaces group `group`'s solver (index into groups()), e.g. by a FailoverSolver. The group's
  // tracks are NOT carried over: they are reported Deleted in the next step, and the new
  // solver's local ids get fresh global ids. Throws std::out_of_range for a bad index,
  // std::invalid_argument for a null solver.
  void replaceGroupSolver(std::size_t group, std::unique_ptr<GroupSolver> solver);
  // A fresh, empty local solver for group `group` (throws std::out_of_range for a bad index).
  // Every ClassSolver the Tracker uses is made here.
  std::unique_ptr<ClassSolver> makeLocalSolver(std::size_t group) const;
  const ClassGroup& group(std::size_t group) const;

 private:
  Tracker(const TrackerConfig& config, Executor* executor);
  // Throw FrameRefused for an invalid frame (its detections, or one over limits.max_detections;
  // its embeddings and presence mask).
  void validateDetections(const Frame& frame) const;
  void validateEmbeddings(const Frame& frame) const;
  // Groups with tracks or detections this frame into active_; returns their summed pairs.
  std::size_t findActiveGroups();
  // The frame step() finishes after prepare(): `frame` itself, or a copy in sanitized_ with its
  // invalid rows marked absent (counted in result_.invalid_embeddings).
  const Frame& usableAfterPrepare(const Frame& frame);
  // Fills group_detections_ (the detections each group's solver gets) and returns the count of
  // those scored too low for any; throws FrameRefused when a group is over limits.max_cost_cells.
  int splitByGroup(const Frame& frame);
  // Reports the tracks of `ended` that group g's map knows as Deleted, then forgets the map.
  void retire(std::size_t g, const std::vector<TrackReport>& ended);
  // A frame submitted and not yet collected: the group split submit() made.
  struct InFlight {
    const Frame* frame = nullptr;
    std::vector<std::vector<int>> detections;  // per group
    std::vector<int> active;                   // groups submitted, ascending
    std::size_t pairs = 0;
    int ignored = 0;
    double submit_us = 0.0;
  };
  // Splits `frame` into `slot` (detections per group, low scorers counted) and checks every
  // group's sub-problem against limits.max_cost_cells with `tracks` per group (throws FrameRefused).
  void split(const Frame& frame, const std::vector<std::size_t>& tracks, std::vector<std::vector<int>>& detections,
             int& ignored) const;
  // Steps `active` groups of `frame` (already submitted) and merges them into result_; on the
  // executor when `pairs` reaches config.parallel_min_pairs (0: on this thread).
  void finish(const Frame& frame, const std::vector<std::vector<int>>& detections, const std::vector<int>& active,
              std::size_t pairs);

  TrackerConfig config_;
  ClassNames classes_;
  ClassGroups groups_;
  std::vector<std::unique_ptr<GroupSolver>> solvers_;
  std::vector<double> lowest_scores_;  // per group: lowestSolvedScore() of its parameters
  std::vector<char> uses_embeddings_;  // per group: stage 2 on (prepare() asks for nothing otherwise)
  std::vector<const std::vector<TrackReport>*> reports_;  // per group: of its last step
  // Per group: tracks of a solver replaceGroupSolver removed, reported Deleted in the next step.
  std::vector<std::vector<TrackReport>> removed_;
  std::vector<char> removed_pending_;
  std::unique_ptr<WorkerPool> own_pool_;  // when no executor was given
  Executor* executor_ = nullptr;
  std::uint64_t next_id_ = 1;
  // Per group: (local id, global id) of its live tracks, ascending local id. Bounded by the
  // number of live tracks: entries go when their track is deleted.
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> ids_;
  std::vector<std::vector<int>> group_detections_;
  std::vector<int> active_;  // groups with work this frame, ascending
  // prepare()'s state: which frame, its groups' pairs and ignored count, its answer.
  bool prepared_ = false;
  std::int64_t prepared_frame_ = 0;
  std::size_t prepared_pairs_ = 0;
  int prepared_ignored_ = 0;
  double prepare_us_ = 0.0, prepare_match_us_ = 0.0;
  std::vector<const std::vector<int>*> open_;  // per active group: matchFirstStage's answer
  std::vector<int> needed_;
  Frame sanitized_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> ids_scratch_;
  FrameResult result_;
  std::deque<InFlight> in_flight_;  // submitted, oldest first
  std::vector<InFlight> spare_;     // collected slots, kept for their vectors
  std::size_t max_in_flight_ = 1;
  std::vector<std::size_t> tracks_scratch_;  // per group: track counts for split()
  std::vector<int> task_order_;  // finish(): active groups, the slowest of the last frame first
  // finish(): per group, the global id of each of its last reports that had one (0: a new track),
  // looked up by the group's task on its own thread.
  std::vector<std::vector<std::uint64_t>> known_ids_;
  // finish(): where each run of result_.tracks ends, and the scratch of their merge by id.
  std::vector<std::size_t> run_ends_;
  std::vector<TrackReport> merged_;
  std::vector<std::pair<std::uint64_t, std::size_t>> heads_;
};

}  // namespace cort
