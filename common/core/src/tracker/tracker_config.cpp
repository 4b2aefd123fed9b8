#include "cort/tracker/tracker_config.hpp"

#include <cmath>
#include <stdexcept>

namespace cort {

namespace {
void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}
}  // namespace

void applyMode(TrackerConfig& config, TrackerMode mode) {
  switch (mode) {
    case TrackerMode::Cort: break;
    case TrackerMode::Monolithic:
      config.monolithic_groups = true;
      config.assignment.algorithm = AssignmentKind::Hungarian;
      break;
    case TrackerMode::IouOnly: config.stage2.enabled = false; break;
  }
}

TrackerMode parseTrackerMode(const std::string& name) {
  if (name == "cort") return TrackerMode::Cort;
  if (name == "monolithic") return TrackerMode::Monolithic;
  if (name == "iou-only") return TrackerMode::IouOnly;
  throw std::invalid_argument("unknown mode '" + name + "' (expected cort, monolithic or iou-only)");
}

const char* toString(TrackerMode mode) {
  switch (mode) {
    case TrackerMode::Cort: return "cort";
    case TrackerMode::Monolithic: return "monolithic";
    case TrackerMode::IouOnly: return "iou-only";
  }
  return "?";
}

void validate(const TrackerConfig& c) {
  require(!c.classes.empty(), "classes must list at least one class");
  require(c.threads >= 0, "threads must be >= 0 (0 = one per core)");
  require(c.parallel_min_pairs >= 0, "parallel_min_pairs must be >= 0");
  require(std::isfinite(c.min_score), "detection.min_score must be finite");
  require(std::isfinite(c.init_score), "track.init_score must be finite");
  require(c.lifecycle.in_patience >= 0, "track.in_patience must be >= 0");
  require(c.lifecycle.out_patience >= 1, "track.out_patience must be >= 1");
  require(std::isfinite(c.stage1.max_cost) && c.stage1.max_cost > 0.0 && c.stage1.max_cost <= 2.0,
          "stage1.max_cost must be in (0, 2]");
  require(c.stage2.history >= 1 && c.stage2.history <= 1024, "stage2.history must be in [1, 1024]");
  require(std::isfinite(c.stage2.max_cost) && c.stage2.max_cost > 0.0 && c.stage2.max_cost <= 2.0,
          "stage2.max_cost must be in (0, 2]");
  require(std::isfinite(c.recovery.min_score), "recovery.min_score must be finite");
  require(!c.recovery.enabled || c.recovery.min_score <= c.min_score,
          "recovery.min_score must not exceed detection.min_score");
  require(std::isfinite(c.recovery.max_cost) && c.recovery.max_cost > 0.0 && c.recovery.max_cost <= 2.0,
          "recovery.max_cost must be in (0, 2]");
  require(std::isfinite(c.motion.std_position) && c.motion.std_position > 0.0,
          "motion.std_position must be > 0");
  require(std::isfinite(c.motion.std_velocity) && c.motion.std_velocity > 0.0,
          "motion.std_velocity must be > 0");
  require(std::isfinite(c.motion.std_measurement) && c.motion.std_measurement > 0.0,
          "motion.std_measurement must be > 0");
  require(c.offline.max_interpolation_gap >= 0 && c.offline.max_interpolation_gap <= 10000,
          "offline.max_interpolation_gap must be in [0, 10000]");
  require(c.offline.min_track_hits >= 0, "offline.min_track_hits must be >= 0");
  require(std::isfinite(c.assignment.dummy_margin) && c.assignment.dummy_margin > 0.0,
          "assignment.dummy_margin must be > 0");
  const ClassNames names(c.classes);  // throws on duplicates
  (void)makeClassGroups(c, names);    // throws on bad groups
}

ClassGroups makeClassGroups(const TrackerConfig& config, const ClassNames& classes) {
  if (config.monolithic_groups) return ClassGroups::single(classes);
  return ClassGroups(classes, config.groups);
}

}  // namespace cort
