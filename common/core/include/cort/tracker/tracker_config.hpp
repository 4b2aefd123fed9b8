#pragma once
// Every tracker parameter, as plain data. The key table (config_keys.hpp) maps each YAML key to its
// field here, with its range and documentation; the defaults here are the defaults everywhere.

#include <string>
#include <vector>

#include "cort/assignment/assignment_algorithm.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/config_value.hpp"
#include "cort/tracker/frame_limits.hpp"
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
  // g: a pair is admissible only when the detection overlaps the track's predicted box grown on
  // each side by g standard deviations of the filter's centre (x and y); 0 = no gate (dense).
  double motion_gate = 0.0;
};

// When the re-ID model runs (lazy_reid.hpp). Eager embeds every detection; lazy asks, per frame,
// only for the detections stage 1 leaves unmatched (Tracker::prepare), and every refresh_period
// frames for all of them, so that tracks matched on geometry keep refreshing their history. The
// tracker core does not read these: the callers (cort-track, cort-tracker) do.
enum class ReidMode { Eager, Lazy };

struct ReidParams {
  ReidMode mode = ReidMode::Eager;
  // 0: never refresh. The default: on the rendered camera clip a refresh every 5 or 10 frames
  // lost 15 pedestrian IDF1 points and on synthetic scenes up to 2 (docs/results.md "Lazy re-ID").
  int refresh_period = 0;
};

// Low-score recovery (ByteTrack's second association): detections scoring in
// [min_score, detection.min_score) never start tracks, but an effective track left unmatched
// by both stages may take one on geometry. Partly occluded objects score low, and this keeps their
// tracks alive without letting clutter start new ones.
struct RecoveryParams {
  bool enabled = false;
  double min_score = 0.1;
  double max_cost = 0.5;  // on the stage-1 metric: 1 - CIoU < 0.5
  // Also offer them to the tentative tracks stage 1 left unmatched (which a miss would delete), in
  // the same assignment, so a partly occluded new object can still be confirmed.
  bool tentative = false;
};

struct AssignmentParams {
  AssignmentKind algorithm = AssignmentKind::JonkerVolgenant;
  double dummy_margin = 1.0;  // k in V = max + k (Hungarian only)
  // Solve gated stages (stage 1 and recovery with max_cost <= 1, stage 2 with a motion gate) on
  // their admissible pairs only, by connected components (sparse_assignment.hpp). The result is
  // the dense path's; false keeps the dense cost matrices (for comparison). Jonker-Volgenant only.
  bool sparse = true;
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

// A parameter that one class group sets to its own value. `key` is a key of the table that may be
// set per group (ConfigKey::per_group), e.g. "stage1.max_cost".
struct ParameterOverride {
  std::string key;
  ConfigValue value;
};

// The parameters one class group sets differently from the rest, by the group's name: a
// configured group's name, a class's name for the group of its own that a class no group names
// gets, or "all" for the monolithic group.
struct GroupOverrides {
  std::string group;
  std::vector<ParameterOverride> parameters;  // at most one per key
};

struct TrackerConfig {
  std::vector<std::string> classes = {"object"};
  // Empty: one group per class. See ClassGroups for the rules.
  std::vector<ClassGroupSpec> groups;
  bool monolithic_groups = false;  // set by TrackerMode::Monolithic: one group "all"
  // Per-group parameters (YAML: groups.<name>.<key>), kept apart from `groups` and found by name:
  // giving a class's own group a parameter must not make it a configured group, which would move
  // it to the front of the group order and so change the track ids.
  std::vector<GroupOverrides> group_overrides;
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
  ReidParams reid;
  RecoveryParams recovery;
  MotionNoise motion;
  // Observation-centric re-update (OC-SORT): when a track is matched again after misses, replay
  // the missed frames with observations interpolated between the last detection and this one,
  // so the velocity is not left corrupted by a long stretch of dead reckoning.
  bool reupdate_after_misses = false;
  // A new track starts with the median (the upper one for an even count) centre velocity of the
  // group's established tracks (at least 3 matches) matched in its birth frame, when there are at
  // least 2 of them, instead of at rest (ClassSolver). When the camera turns, every object moves
  // the same way at once; a track born at rest is left behind, and its next detection starts
  // another track (or is taken by a neighbour).
  bool birth_velocity = false;
  AssignmentParams assignment;
  OutputParams output;
  OfflineParams offline;
  FrameLimits limits;
};

// Applies a mode on top of a configuration: Monolithic forces one group and the Hungarian
// algorithm, and keeps only group "all"'s parameters (the baseline solves one problem with the
// top-level parameters, so a preset's per-group parameters do not apply there); IouOnly disables
// stage 2 (in every group: it drops stage2.enabled overrides); Cort changes nothing.
void applyMode(TrackerConfig& config, TrackerMode mode);
// The groups whose parameters applyMode(Monolithic) drops from `config`, in order.
std::vector<std::string> monolithicDropsOverrides(const TrackerConfig& config);
TrackerMode parseTrackerMode(const std::string& name);  // "cort" | "monolithic" | "iou-only"
const char* toString(TrackerMode mode);

// Checks every key's range (config_keys.hpp), the rules between keys, the classes and groups, and
// each group's overrides: that the group exists, that the key may be set per group, and the
// group's effective parameters. Throws std::invalid_argument naming the offending key, e.g.
// "track.in_patience must be >= 0" or "groups.Pedestrian.stage1.max_cost must be in (0, 2]".
void validate(const TrackerConfig& config);

// The class groups a configuration describes.
ClassGroups makeClassGroups(const TrackerConfig& config, const ClassNames& classes);

// The group of `groups` named `name`. Throws std::invalid_argument "groups.<name>: no class group
// of that name (groups: ...)", saying which group holds the class when `name` is a class's name.
const ClassGroup& findClassGroup(const ClassGroups& groups, const ClassNames& classes, const std::string& name);

// The parameters `group`'s solver runs with: `config` with the group's overrides applied (and no
// overrides left in it). Every ClassSolver is built from this, in the Tracker and in cort-solver.
// Throws std::invalid_argument for an override that names an unknown or non-per-group key.
TrackerConfig groupConfig(const TrackerConfig& config, const ClassGroup& group);

// Sets group `group`'s `key` to `value`, replacing an earlier value of that key.
void setGroupParameter(TrackerConfig& config, const std::string& group, const std::string& key, ConfigValue value);

// The lowest detection score a solver with these parameters is given: recovery.min_score when
// recovery is on (lower scorers are recovery candidates only), detection.min_score otherwise.
// The Tracker counts lower ones as ignored.
double lowestSolvedScore(const TrackerConfig& config);

}  // namespace cort
