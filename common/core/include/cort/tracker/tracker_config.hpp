#pragma once
// Every tracker parameter, as plain data. deploy/config/README.md documents each key of the YAML
// form (read by cort_config); the defaults here are the defaults there.

#include <string>
#include <vector>

#include "cort/assignment/assignment_algorithm.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/geometry/box_similarity.hpp"
#include "cort/track/kalman_filter.hpp"
#include "cort/track/track_lifecycle.hpp"

namespace cort {

// The three ways the paper runs the tracker.
enum class TrackerMode {
  Cort,        // configured groups (default one per class), two-stage cascade
  Monolithic,  // one group of every class and the padded Hungarian: the DeepSORT-style baseline
  IouOnly,     // configured groups, stage 1 only
};

struct StageOneParams {
  BoxMetric metric = BoxMetric::Ciou;
  double max_cost = 0.7;  // admissible when 1 - CIoU < max_cost, i.e. CIoU > 0.3
};

struct StageTwoParams {
  bool enabled = true;
  int history = 10;        // h: embeddings kept per track
  double max_cost = 0.3;   // admissible when 1 - max cos < max_cost
};

// Low-score recovery (ByteTrack's second association): detections scoring in
// [min_score, detection.min_score) never start tracks, but an effective track left unmatched
// by both stages may take one on geometry. Partly occluded objects score low, and this keeps their
// tracks alive without letting clutter start new ones.
struct RecoveryParams {
  bool enabled = false;
  double min_score = 0.1;
  double max_cost = 0.5;  // on the stage-1 metric: 1 - CIoU < 0.5
};

struct AssignmentParams {
  AssignmentKind algorithm = AssignmentKind::JonkerVolgenant;
  double dummy_margin = 1.0;  // k in V = max + k (Hungarian only)
};

// Which boxes a track reports.
enum class ReportedBox {
  Filtered,   // the Kalman posterior (the prediction when dead-reckoning)
  Detection,  // the matched detection's box (the prediction when dead-reckoning)
};

struct OutputParams {
  ReportedBox box = ReportedBox::Filtered;
  bool tentative = false;     // also write tracks that are not confirmed yet
  bool dead_reckoned = false;  // also write effective tracks that missed this frame
};

// Offline refinement for batch runs (see offline_track_buffer.hpp); the real-time tracker ignores it.
struct OfflineParams {
  bool backfill_tentative = false;
  int max_interpolation_gap = 0;  // 0 = off
  int min_track_hits = 0;         // drop whole tracks matched fewer times than this; 0 = off

  bool enabled() const { return backfill_tentative || max_interpolation_gap > 0 || min_track_hits > 0; }
};

struct TrackerConfig {
  std::vector<std::string> classes = {"object"};
  // Empty: one group per class. See ClassGroups for the rules.
  std::vector<ClassGroupSpec> groups;
  bool monolithic_groups = false;  // set by TrackerMode::Monolithic: one group "all"
  int threads = 0;                 // worker threads; 0 = one per core
  // A frame whose groups hold fewer (tracks + 1) x (detections + 1) pairs than this, summed, is
  // solved on the calling thread: handing work to another core costs a few microseconds, more
  // than a small frame takes. Results are identical either way.
  int parallel_min_pairs = 300;
  double min_score = 0.0;          // detections scored below are not tracked at all
  double init_score = 0.0;         // a detection must score at least this to start a track
  LifecycleParams lifecycle;
  StageOneParams stage1;
  StageTwoParams stage2;
  RecoveryParams recovery;
  MotionNoise motion;
  // Observation-centric re-update (OC-SORT): when a track is matched again after misses, replay
  // the missed frames with observations interpolated between the last detection and this one,
  // so the velocity is not left corrupted by a long stretch of dead reckoning.
  bool reupdate_after_misses = false;
  AssignmentParams assignment;
  OutputParams output;
  OfflineParams offline;
};

// Applies a mode on top of a configuration: Monolithic forces one group and the Hungarian
// solver, IouOnly disables stage 2, Cort changes nothing.
void applyMode(TrackerConfig& config, TrackerMode mode);
TrackerMode parseTrackerMode(const std::string& name);  // "cort" | "monolithic" | "iou-only"
const char* toString(TrackerMode mode);

// Throws std::invalid_argument naming the offending key, e.g. "track.in_patience must be >= 0".
void validate(const TrackerConfig& config);

// The class groups a configuration describes.
ClassGroups makeClassGroups(const TrackerConfig& config, const ClassNames& classes);

}  // namespace cort
