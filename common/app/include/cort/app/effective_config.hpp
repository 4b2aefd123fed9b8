#pragma once
// The tracker configuration a process runs, built the same way in every tool from its common
// options (common_options.hpp), in this order:
//   1. -c FILE or PRESET, else $CORT_CONFIG, else the configuration directory's tracker.yaml
//      (config_search.hpp); none of them: the default preset, by one rule for every tool:
//      defaultPreset() of the tool's input ("mot" for MOTChallenge input, else "kitti")
//   2. --set KEY=VALUE overrides, in order
//   3. -t threads, -g groups (per-class, all, or a spec list)
//   4. the mode: -m, else the configuration's `mode` key
//   5. checks: -g conflicts with the monolithic mode (one group of every class) unless it is
//      `all`; validate() for every mode. The monolithic mode leaves the configured groups'
//      parameters out (applyMode), which `notes` says.
// Errors: a missing or malformed file or preset is config::ConfigError (exit 1); a --set that does
// not apply, a bad -g or -m, or the conflict are UsageError (exit 2); validation failures are
// std::invalid_argument (exit 1).
//
// Whether a configuration was given (-c, $CORT_CONFIG or the directory's file) is kept
// (`default_config`): the default preset is only the last resort.

#include <string>
#include <vector>

#include "cort/app/common_options.hpp"
#include "cort/app/sequence_source.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/tracker/tracker_config.hpp"

namespace cort::app {

// The preset used when no -c is given: "mot" for MOTChallenge input, else "kitti" (also for the
// processes that read no input files: cort-tracker, cort-record, cort-solver).
std::string defaultPreset(InputFormat input = InputFormat::Auto);

// What a tool says when the monolithic mode leaves out the parameters `config` gives class groups
// (applyMode), or "" when it gives none.
std::string monolithicNote(const TrackerConfig& config);

struct EffectiveConfig {
  config::CortConfig config;       // steps 1-3; `mode` is modes.front()
  std::vector<TrackerMode> modes;  // one, or several when the tool compares modes (cort-track)
  std::vector<std::string> mode_names;  // as given (for labels), same order as `modes`
  std::string source;              // "preset kitti" or the file's path
  std::string origin;              // where it was chosen: "-c", "$CORT_CONFIG", the directory's file; empty: none
  bool default_config = false;     // none given (config_search.hpp): `source` is defaultPreset()
  // What the tool should say before it runs (one line each): per-group parameters a monolithic
  // mode does not use.
  std::vector<std::string> notes;

  // config.tracker with `mode` applied (already validated).
  TrackerConfig tracker(TrackerMode mode) const;
  TrackerConfig tracker() const { return tracker(modes.front()); }
  // What --print-config prints: the first mode applied and `mode` set, so that loading it again
  // gives the same tracker.
  config::CortConfig printable() const;
};

// `input` picks the default preset. `mode_list`: -m may be a comma list of modes.
EffectiveConfig effectiveConfig(const CommonOptions& options, InputFormat input = InputFormat::Auto,
                                bool mode_list = false);

}  // namespace cort::app
