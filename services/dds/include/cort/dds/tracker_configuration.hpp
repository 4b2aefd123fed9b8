#pragma once
// The configuration a pipeline runs, as cort/tracker_config carries it: cort-tracker publishes its
// own (msg::TrackerConfiguration), cort-solver adopts it or checks its own against it, and
// cort-record names classes with it. The tracker's TrackFrames, GroupFrames and SolverStatus
// carry its fingerprint.
//
// The published configuration is the effective one (config file or preset, --set, --groups,
// --mode) with the execution keys `threads` and `parallel_min_pairs` at their defaults: they say
// how one process uses its cores and never change a track (the determinism guarantee), so a
// tracker on 8 threads and a solver on its own core run the same configuration.
// The fingerprint is config::configFingerprint() of it, 64-bit FNV-1a of its canonical YAML
// (config::toYaml), which is the message's `yaml`: parsing that text gives the same fingerprint.

#include <cstdint>
#include <string>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "cort.h"

namespace cort::dds {

// `tracker` with `mode` applied already (what a Tracker runs) and the mode's name, with the
// execution keys at their defaults.
config::CortConfig pipelineConfig(const TrackerConfig& tracker, TrackerMode mode);
inline std::uint64_t pipelineFingerprint(const TrackerConfig& tracker, TrackerMode mode) {
  return config::configFingerprint(pipelineConfig(tracker, mode));
}

// This host's name ("unknown" when it has none).
std::string hostName();
// "<host>:<pid>" of this process: the key of its TrackerConfiguration, and the prefix of the
// solver ids it announces.
std::string processId();

// The longest YAML a TrackerConfiguration may carry (a canonical configuration takes a few KB).
inline constexpr std::size_t kMaxConfigurationYaml = std::size_t{1} << 20;

// The message for `config` (a pipelineConfig()): fingerprint, YAML, class names, group names and
// output policy. Throws std::invalid_argument when `tracker` is not a process key
// (checkProcessKey).
msg::TrackerConfiguration toConfigurationMessage(const config::CortConfig& config, const std::string& tracker);

// The bounds of a received configuration, checked before any of it is used: the tracker key (no
// control characters), the YAML (at most kMaxConfigurationYaml bytes), class_names and groups (at
// most kMaxClassNames, each a name: convert.hpp's kMaxName bytes, no control characters, class
// names not empty). Throws std::invalid_argument "cort/tracker_config of tracker '<id>': <what>".
void validate(const msg::TrackerConfiguration& message);

// A received configuration, checked: validate(), its YAML parses and validates, and its
// fingerprint is the YAML's. Throws std::invalid_argument "cort/tracker_config of tracker '<id>': <what>" otherwise.
struct AdoptedConfiguration {
  config::CortConfig config;  // as published
  TrackerConfig tracker;      // config.tracker with config.mode applied: what a solver runs
  std::uint64_t fingerprint = 0;
  std::string tracker_id;
};
AdoptedConfiguration fromConfigurationMessage(const msg::TrackerConfiguration& message);

// Where two canonical YAML texts (config::toYaml) first differ, line by line: the key's dotted
// path ("stage1.max_cost", "groups.Car.stage1.max_cost") and each side's value there ("(absent)"
// when that side has no such line). Empty `key` when the texts are equal.
struct ConfigDifference {
  std::string key;
  std::string first, second;
  // "stage1.max_cost: 0.5 (<first_name>) vs 0.7 (<second_name>)"; "" when equal.
  std::string describe(const std::string& first_name, const std::string& second_name) const;
};
ConfigDifference firstDifference(const std::string& first_yaml, const std::string& second_yaml);

}  // namespace cort::dds
