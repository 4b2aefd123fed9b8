#include "cort/tracker/config_keys.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace cort {

namespace {

[[noreturn]] void wrongType(const std::string& path, const std::string& expected) {
  throw std::invalid_argument(path + " must be " + expected);
}

ConfigKey key(std::string path, ConfigType type, bool per_group, std::string doc) {
  ConfigKey k;
  k.path = std::move(path);
  k.type = type;
  k.per_group = per_group;
  k.doc = std::move(doc);
  return k;
}

// `access` is a generic lambda, [](auto& c) -> auto& { return c.field; }, so one expression gives
// both the const read and the write.
template <typename Access>
ConfigKey boolKey(std::string path, bool per_group, Access access, std::string doc) {
  ConfigKey k = key(path, ConfigType::Boolean, per_group, std::move(doc));
  k.get = [access](const TrackerConfig& c) -> ConfigValue { return access(c); };
  k.set = [access, path](TrackerConfig& c, const ConfigValue& v) {
    if (const bool* b = std::get_if<bool>(&v)) {
      access(c) = *b;
    } else {
      wrongType(path, "true or false");
    }
  };
  return k;
}

template <typename Access>
ConfigKey integerKey(std::string path, bool per_group, Access access, std::optional<ConfigBound> min,
                     std::optional<ConfigBound> max, std::string doc) {
  ConfigKey k = key(path, ConfigType::Integer, per_group, std::move(doc));
  k.min = min;
  k.max = max;
  k.get = [access](const TrackerConfig& c) -> ConfigValue { return access(c); };
  k.set = [access, path](TrackerConfig& c, const ConfigValue& v) {
    if (const int* i = std::get_if<int>(&v)) {
      access(c) = *i;
    } else {
      wrongType(path, "an integer");
    }
  };
  return k;
}

template <typename Access>
ConfigKey numberKey(std::string path, bool per_group, Access access, std::optional<ConfigBound> min,
                    std::optional<ConfigBound> max, std::string doc) {
  ConfigKey k = key(path, ConfigType::Number, per_group, std::move(doc));
  k.min = min;
  k.max = max;
  k.get = [access](const TrackerConfig& c) -> ConfigValue { return access(c); };
  k.set = [access, path](TrackerConfig& c, const ConfigValue& v) {
    if (const double* d = std::get_if<double>(&v)) {
      access(c) = *d;
    } else if (const int* i = std::get_if<int>(&v)) {
      access(c) = *i;
    } else {
      wrongType(path, "a number");
    }
  };
  return k;
}

template <typename Enum, typename Access>
ConfigKey choiceKey(std::string path, bool per_group, std::vector<std::pair<std::string, Enum>> options, Access access,
                    std::string doc) {
  ConfigKey k = key(path, ConfigType::Choice, per_group, std::move(doc));
  for (const auto& option : options) k.choices.push_back(option.first);
  k.get = [access, options](const TrackerConfig& c) -> ConfigValue {
    for (const auto& [name, value] : options) {
      if (value == access(c)) return name;
    }
    return std::string("?");
  };
  k.set = [access, options, path, choices = k.choices](TrackerConfig& c, const ConfigValue& v) {
    const std::string* name = std::get_if<std::string>(&v);
    if (name != nullptr) {
      for (const auto& [label, value] : options) {
        if (label == *name) {
          access(c) = value;
          return;
        }
      }
    }
    std::string expected;
    for (const auto& choice : choices) expected += (expected.empty() ? "" : ", ") + choice;
    wrongType(path, "one of " + expected);
  };
  return k;
}

ConfigBound atLeast(double v) { return {v, true}; }
ConfigBound above(double v) { return {v, false}; }
ConfigBound atMost(double v) { return {v, true}; }
const std::optional<ConfigBound> kNone;

// The pool never needs more threads than groups; this bounds what a configuration may ask for.
constexpr double kMaxThreads = 1024;
// motion.std_*: fractions of the box size. Below 1e-6 the squared noise of a 1e-3 px box
// underflows and the filter's innovation covariance becomes singular; above 1000 box sizes the
// filter means nothing. Within both, with boxes within kMaxBoxCoordinate (box_check.hpp), every
// Kalman term is finite.
constexpr double kMinNoise = 1e-6, kMaxNoise = 1000;

// A bound as the reference and the error messages write it: "0", "2", "0.5".
std::string formatBound(double v) {
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return formatConfigValue(v);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<ConfigKey> makeTable() {
  constexpr bool kPerGroup = true, kShared = false;
  std::vector<ConfigKey> t;

  ConfigKey classes = key("classes", ConfigType::Names, kShared,
                          "The object classes, in order. A class's position is its id. Names match detections "
                          "case-insensitively (`car` matches KITTI's `Car`).");
  t.push_back(std::move(classes));
  t.push_back(key("groups", ConfigType::Groups, kShared,
                  "The solver units, and the parameters a group sets for itself (see *Class groups* below)."));
  ConfigKey mode = key("mode", ConfigType::Choice, kShared,
                       "`cort` uses the configured groups and both stages. `monolithic` is the DeepSORT-style "
                       "baseline: one group of every class, solved by the padded Hungarian. `iou-only` turns "
                       "stage 2 off (in every group). `--mode` overrides it.");
  for (TrackerMode m : {TrackerMode::Cort, TrackerMode::Monolithic, TrackerMode::IouOnly})
    mode.choices.push_back(toString(m));
  t.push_back(std::move(mode));
  t.push_back(integerKey(
      "threads", kShared, [](auto& c) -> auto& { return c.threads; }, atLeast(0), atMost(kMaxThreads),
      "Worker threads for the class groups and a large group's sparse work items; 0 means one per core. A "
      "tracker's own pool never has more threads than the larger of the groups and the cores. The output is the "
      "same for every value."));
  t.push_back(integerKey(
      "parallel_min_pairs", kShared, [](auto& c) -> auto& { return c.parallel_min_pairs; }, atLeast(0), kNone,
      "A frame is solved on the calling thread alone when its groups hold fewer than this many (tracks + 1) × "
      "(detections + 1) pairs, summed. Handing a group to another core costs a few microseconds, which is more "
      "than a small frame takes: on this machine 2 threads lose to 1 below about 300 pairs and win above it "
      "(`cort-bench`). 0 always uses the pool."));

  t.push_back(numberKey(
      "detection.min_score", kPerGroup, [](auto& c) -> auto& { return c.min_score; }, kNone, kNone,
      "Detections scoring below this are not tracked at all. They are counted in "
      "`FrameResult::ignored_detections`, not dropped silently. Scores are in [0, 1] (PointRCNN "
      "logits are mapped by the logistic function, see `common/io`)."));

  t.push_back(integerKey(
      "track.in_patience", kPerGroup, [](auto& c) -> auto& { return c.lifecycle.in_patience; }, atLeast(0), kNone,
      "Consecutive matches after the birth detection before a tentative track becomes "
      "effective. 0 makes a track effective at birth. With 2, a track is confirmed on its third "
      "consecutive detection."));
  t.push_back(integerKey(
      "track.out_patience", kPerGroup, [](auto& c) -> auto& { return c.lifecycle.out_patience; }, atLeast(1), kNone,
      "An effective track is deleted at its `out_patience`-th consecutive miss. Until then it "
      "is dead-reckoned on the Kalman prediction."));
  t.push_back(numberKey(
      "track.init_score", kPerGroup, [](auto& c) -> auto& { return c.init_score; }, kNone, kNone,
      "A leftover detection must score at least this to start a track."));
  t.push_back(numberKey(
      "track.confirm_score", kPerGroup, [](auto& c) -> auto& { return c.lifecycle.confirm_score; }, atLeast(0), kNone,
      "A track whose birth detection scores at least this is effective at once, and so reported from its first "
      "frame; other births still wait `in_patience` matches. Online, the frames a confident track waits are "
      "lost (only the offline backfill gives them back), while a doubtful one is still held back until it is "
      "seen again. 0 turns it off (`in_patience: 0` confirms every birth)."));

  t.push_back(choiceKey<BoxMetric>(
      "stage1.metric", kPerGroup,
      {{"iou", BoxMetric::Iou}, {"giou", BoxMetric::Giou}, {"diou", BoxMetric::Diou}, {"ciou", BoxMetric::Ciou}},
      [](auto& c) -> auto& { return c.stage1.metric; },
      "The similarity s between a track's predicted box and a detection. The cost is 1 − s. CIoU is the "
      "paper's choice; it is clamped to [−1, 1], so the cost is in [0, 2]."));
  t.push_back(numberKey(
      "stage1.max_cost", kPerGroup, [](auto& c) -> auto& { return c.stage1.max_cost; }, above(0), atMost(2),
      "A pair can be matched only when its cost is strictly below this: 0.7 means CIoU > 0.3."));

  t.push_back(boolKey(
      "stage2.enabled", kPerGroup, [](auto& c) -> auto& { return c.stage2.enabled; },
      "Run stage 2 on the tracks and detections stage 1 left over. It is also skipped, frame by "
      "frame, when a frame has no embeddings (IoU-only operation)."));
  t.push_back(integerKey(
      "stage2.history", kPerGroup, [](auto& c) -> auto& { return c.stage2.history; }, atLeast(1), atMost(1024),
      "h: how many embeddings each track keeps, in a ring buffer. Memory per track is fixed at "
      "h × dimension floats."));
  t.push_back(numberKey(
      "stage2.max_cost", kPerGroup, [](auto& c) -> auto& { return c.stage2.max_cost; }, above(0), atMost(2),
      "Cost 1 − max_k cos(f_track_k, f_det) must be below this: 0.3 means a cosine similarity "
      "above 0.7 to at least one stored view."));

  t.push_back(numberKey(
      "stage2.motion_gate", kPerGroup, [](auto& c) -> auto& { return c.stage2.motion_gate; }, atLeast(0),
      atMost(1000),
      "g: with g > 0 a stage-2 pair is admissible only when the detection's box overlaps the track's predicted box "
      "grown on each side by g standard deviations of the Kalman filter's centre (its uncertainty, which grows "
      "while the track dead-reckons). Stage 2 then runs sparse by components like stage 1 (`assignment.sparse`). "
      "0, the default, gates nothing: stage 2 stays dense, as in the paper. Measured with `tools/eval-synth.sh` "
      "(its `--help` has the commands: cort-synth, 500 frames, seed 1, cort-track preset `synthetic`; every g from "
      "1 to 12 gave the same tracks): class-averaged HOTA "
      "78.14 → 78.33 on `crowded` and 82.89 → 83.00 on `mix-3-3-3` (fewer false positives), but 78.94 → 76.68 "
      "(IDF1 90.40 → 87.02) on `reentry`: an object that comes back far from where it left is no longer "
      "re-identified. KITTI dev has no embeddings, so stage 2 never runs there and the gate changes nothing."));

  t.push_back(choiceKey<ReidMode>(
      "reid.mode", kShared, {{"eager", ReidMode::Eager}, {"lazy", ReidMode::Lazy}},
      [](auto& c) -> auto& { return c.reid.mode; },
      "`eager` embeds every detection of every frame. `lazy` (the paper's re-ID only when needed) asks, per "
      "frame, only for the embeddings of the detections stage 1 left unmatched, which are the only ones stage 2 "
      "and new tracks use; a track matched in stage 1 then keeps its appearance history as it was, except on "
      "refresh frames. `cort-track` uses only those rows of its embeddings file; `cort-tracker` asks `cort-reid` "
      "for them on `cort/embedding_requests` (docs/dds-interface.md)."));
  t.push_back(integerKey(
      "reid.refresh_period", kShared, [](auto& c) -> auto& { return c.reid.refresh_period; }, atLeast(0),
      atMost(1000000),
      "In `lazy` mode, frames whose number is a multiple of this ask for every detection's embedding, so that "
      "tracks matched on geometry refresh their appearance history. 0 never refreshes (the default: it scored "
      "best in every measurement, docs/results.md \"Lazy re-ID\"); 1 is eager."));

  t.push_back(boolKey(
      "recovery.enabled", kPerGroup, [](auto& c) -> auto& { return c.recovery.enabled; },
      "After stages 1 and 2, match effective tracks that are still unmatched against detections "
      "scoring in [`recovery.min_score`, `detection.min_score`), on the stage-1 metric. These "
      "detections never start tracks."));
  t.push_back(numberKey(
      "recovery.min_score", kPerGroup, [](auto& c) -> auto& { return c.recovery.min_score; }, kNone, kNone,
      "The lowest score considered. With recovery on, it must not exceed "
      "`detection.min_score`."));
  t.push_back(numberKey(
      "recovery.max_cost", kPerGroup, [](auto& c) -> auto& { return c.recovery.max_cost; }, above(0), atMost(2),
      "Gate on the stage-1 cost."));
  t.push_back(boolKey(
      "recovery.tentative", kPerGroup, [](auto& c) -> auto& { return c.recovery.tentative; },
      "Also offer those detections to the tentative tracks that stage 1 left unmatched (a miss deletes a "
      "tentative track), in the same assignment as the effective ones. A new object that is partly occluded "
      "then still gets confirmed."));

  t.push_back(boolKey(
      "motion.reupdate_after_misses", kPerGroup, [](auto& c) -> auto& { return c.reupdate_after_misses; },
      "Observation-centric re-update (OC-SORT). When a track is matched again after k misses, the "
      "filter goes back to its state at the last match and replays the k missed frames with boxes "
      "interpolated on a straight line to the new detection. The velocity therefore reflects the "
      "observed motion, not k frames of drift."));
  t.push_back(boolKey(
      "motion.birth_velocity", kPerGroup, [](auto& c) -> auto& { return c.birth_velocity; },
      "A new track starts with the median centre velocity (the upper one for an even count) of the group's "
      "established tracks (matched at least 3 times) that were matched in its birth frame, when there are at least 2 of them, instead of at rest. When "
      "the camera turns every object moves the same way; a track born at rest is left behind, and its next "
      "detection starts another track or is taken by a neighbour. Off, new tracks start at rest."));
  t.push_back(numberKey(
      "motion.std_position", kPerGroup, [](auto& c) -> auto& { return c.motion.std_position; }, atLeast(kMinNoise),
      atMost(kMaxNoise),
      "Process noise on cx, cy, w, h per frame."));
  t.push_back(numberKey(
      "motion.std_velocity", kPerGroup, [](auto& c) -> auto& { return c.motion.std_velocity; }, atLeast(kMinNoise),
      atMost(kMaxNoise),
      "Process noise on their velocities per frame."));
  t.push_back(numberKey(
      "motion.std_measurement", kPerGroup, [](auto& c) -> auto& { return c.motion.std_measurement; }, atLeast(kMinNoise),
      atMost(kMaxNoise),
      "Detector noise on cx, cy, w, h."));

  // Not per group: the algorithm is the run's (mode monolithic sets it for the one group), and
  // either algorithm finds an optimal matching.
  t.push_back(choiceKey<AssignmentKind>(
      "assignment.algorithm", kShared,
      {{"jonker-volgenant", AssignmentKind::JonkerVolgenant}, {"hungarian", AssignmentKind::Hungarian}},
      [](auto& c) -> auto& { return c.assignment.algorithm; },
      "Jonker–Volgenant finds the optimal gated partial matching directly on the rectangular matrix. The "
      "classical Hungarian pads to a square matrix with V = max + k, assigns everything, then drops pairs at or "
      "above the gate. `mode: monolithic` selects `hungarian`."));
  t.push_back(boolKey(
      "assignment.sparse", kShared, [](auto& c) -> auto& { return c.assignment.sparse; },
      "Solve a gated stage on its admissible pairs only. Stage 1 (and recovery) with `max_cost` <= 1 admits only "
      "boxes that overlap (every metric is at most IoU), so the candidates come from a sort and sweep of the "
      "detections' boxes, only they are scored, and the assignment splits into connected components, each solved on its own small "
      "matrix (in parallel on the worker pool when large); stage 2 the same when `stage2.motion_gate` is on. The "
      "result is the dense path's (the optimum is the union of the components' optima); `false` builds the dense "
      "cost matrices, for comparison. Only with `jonker-volgenant`: the Hungarian assigns before it gates, which "
      "does not split, so `mode: monolithic` stays dense."));
  t.push_back(numberKey(
      "assignment.dummy_margin", kShared, [](auto& c) -> auto& { return c.assignment.dummy_margin; }, above(0),
      atMost(1e6), "k in V = max + k (Hungarian only). Costs are in [0, 2], so any k above that changes nothing."));

  // Not per group: what a run writes is one policy for every track (recorders filter on it).
  t.push_back(choiceKey<ReportedBox>(
      "output.box", kShared, {{"filtered", ReportedBox::Filtered}, {"detection", ReportedBox::Detection}},
      [](auto& c) -> auto& { return c.output.box; },
      "The box a matched track reports: the Kalman posterior, or the matched detection's own box. A "
      "dead-reckoned track always reports its prediction."));
  t.push_back(boolKey(
      "output.tentative", kShared, [](auto& c) -> auto& { return c.output.tentative; },
      "Also write tracks that are not yet confirmed."));
  t.push_back(boolKey(
      "output.dead_reckoned", kShared, [](auto& c) -> auto& { return c.output.dead_reckoned; },
      "Also write effective tracks that missed this frame, at their predicted box."));

  t.push_back(boolKey(
      "offline.backfill_tentative", kShared, [](auto& c) -> auto& { return c.offline.backfill_tentative; },
      "A track that gets confirmed also reports the frames in which it was still tentative. "
      "Online, those frames had to wait for the confirmation."));
  t.push_back(integerKey(
      "offline.max_interpolation_gap", kShared, [](auto& c) -> auto& { return c.offline.max_interpolation_gap; },
      atLeast(0), atMost(10000),
      "A gap of up to this many frames between two matches of the same track is filled with "
      "boxes interpolated on a straight line between the two matched boxes. These replace the "
      "dead-reckoned predictions, or fill frames that would have had no row. 0 turns it off."));
  t.push_back(integerKey(
      "offline.min_track_hits", kShared, [](auto& c) -> auto& { return c.offline.min_track_hits; }, atLeast(0), kNone,
      "Drop a whole track when it was matched fewer than this many times over its life, "
      "counting the birth detection. Short tracks are mostly clutter that happened to persist. "
      "0 turns it off."));

  // Not per group: one bound for the process's memory, whatever the group.
  t.push_back(integerKey(
      "limits.max_detections", kShared, [](auto& c) -> auto& { return c.limits.max_detections; }, atLeast(1), kNone,
      "A frame with more detections than this (every class, any score) is refused whole: not tracked, no "
      "track changed, and the refusal reported (`cort-track` stops with the file and frame; `cort-tracker` "
      "counts it in `invalid_frames`, logs the stream and frame, and goes on)."));
  t.push_back(integerKey(
      "limits.max_cost_cells", kShared, [](auto& c) -> auto& { return c.limits.max_cost_cells; }, atLeast(1), kNone,
      "A frame is refused whole, in the same way, when one class group's assignment would need more cost-matrix "
      "cells than this: the group's live tracks × its detections in the frame, or the square of the larger for "
      "the padded Hungarian (`mode: monolithic`). 4194304 cells are 32 MiB of doubles."));
  return t;
}

std::vector<ConfigSection> makeSections() {
  return {
      {"", "", "", ""},
      {"detection", "", "", ""},
      {"track", "lifecycle, as in the paper", "",
       "A tentative track that misses a frame is deleted at once: it gets no stage 2 and no dead reckoning."},
      {"stage1", "geometry", "", ""},
      {"stage2", "appearance", "", "Only *effective* tracks enter stage 2."},
      {"reid", "when the re-ID model runs", "", ""},
      {"recovery", "low-score recovery, optional",
       "Partly occluded objects often score low. ByteTrack's second association lets the tracks they belong to "
       "survive, without letting clutter start tracks of its own.",
       ""},
      {"motion", "constant-velocity Kalman filter on centre and size",
       "The noise values (`std_*`) are standard deviations, as fractions of the box's own width (for x and w) or "
       "height (for y and h).",
       ""},
      {"assignment", "", "", ""},
      {"output", "", "", ""},
      {"offline", "batch runs only",
       "`cort-track` applies these with hindsight, because a file can afford to look at the future: it writes a "
       "frame once no later frame can change it (a track's rows wait until it reaches `min_track_hits` or ends, "
       "a gap until it is bridged or too long). The real-time tracker (and the DDS service) ignores them.",
       ""},
      {"limits", "work and memory per frame",
       "Bounds that keep a frame's work and memory finite whatever the input: without them one frame of "
       "100,000 detections would build a 100,000 × 100,000 cost matrix on the next. A frame over a limit is "
       "refused before anything is tracked: every track stays exactly as it was, and the next frame sees the "
       "refused one as a missing frame. The defaults are far above any real sequence (tens to a few hundred "
       "detections per frame).",
       ""},
  };
}

}  // namespace

std::string ConfigKey::section() const {
  const auto dot = path.find('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

std::string ConfigKey::name() const {
  const auto dot = path.find('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

std::string ConfigKey::defaultText() const {
  const TrackerConfig defaults;
  if (hasField()) return formatConfigValue(get(defaults));
  switch (type) {
    case ConfigType::Names:
      return "[" + joined(defaults.classes) + "]";
    case ConfigType::Groups:
      return "per-class";
    default:
      return toString(TrackerMode::Cort);  // mode
  }
}

bool ConfigKey::inRange(const ConfigValue& value) const {
  if (type != ConfigType::Integer && type != ConfigType::Number) return true;
  double v = 0.0;
  if (const int* i = std::get_if<int>(&value)) {
    v = *i;
  } else if (const double* d = std::get_if<double>(&value)) {
    v = *d;
  } else {
    return false;
  }
  if (!std::isfinite(v)) return false;
  if (min && (min->inclusive ? v < min->value : v <= min->value)) return false;
  if (max && (max->inclusive ? v > max->value : v >= max->value)) return false;
  return true;
}

std::string ConfigKey::rangeText() const {
  if (min && max) {
    return std::string("in ") + (min->inclusive ? "[" : "(") + formatBound(min->value) + ", " +
           formatBound(max->value) + (max->inclusive ? "]" : ")");
  }
  if (min) return std::string(min->inclusive ? ">= " : "> ") + formatBound(min->value);
  if (max) return std::string(max->inclusive ? "<= " : "< ") + formatBound(max->value);
  return type == ConfigType::Number ? "finite" : "";
}

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> table = makeTable();
  return table;
}

const std::vector<ConfigSection>& configSections() {
  static const std::vector<ConfigSection> sections = makeSections();
  return sections;
}

const ConfigKey* findConfigKey(std::string_view path) {
  for (const ConfigKey& k : configKeys()) {
    if (k.path == path) return &k;
  }
  return nullptr;
}

}  // namespace cort
