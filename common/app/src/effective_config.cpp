#include "cort/app/effective_config.hpp"

#include "cort/app/config_search.hpp"
#include "cort/app/run_main.hpp"
#include "cort/tracker/class_groups.hpp"

namespace cort::app {

std::string defaultPreset(InputFormat input) { return input == InputFormat::Mot ? "mot" : "kitti"; }

std::string monolithicNote(const TrackerConfig& config) {
  const std::vector<std::string> dropped = monolithicDropsOverrides(config);
  if (dropped.empty()) return {};
  std::string names;
  for (const std::string& g : dropped) names += (names.empty() ? "" : ", ") + g;
  return "mode monolithic is one group, all, with the top-level parameters: the parameters of group" +
         std::string(dropped.size() > 1 ? "s " : " ") + names + " are not used";
}

TrackerConfig EffectiveConfig::tracker(TrackerMode mode) const {
  TrackerConfig c = config.tracker;
  applyMode(c, mode);
  return c;
}

config::CortConfig EffectiveConfig::printable() const {
  config::CortConfig c = config;
  c.mode = modes.front();
  c.tracker = tracker(c.mode);
  return c;
}

EffectiveConfig effectiveConfig(const CommonOptions& options, InputFormat input, bool mode_list) {
  EffectiveConfig e;
  const ConfigLocation where = locateConfig(options.config, trackerConfigKind());
  e.default_config = where.isDefault();
  e.origin = where.origin;
  const std::string name = e.default_config ? defaultPreset(input) : where.path.empty() ? where.preset : where.path;
  e.source = where.path.empty() ? "preset " + name : where.path;

  // Loaded once without the overrides, so that an error then is the file's (exit 1) and an error
  // with them is a --set's (exit 2).
  e.config = config::loadConfigOrPreset(name);
  if (!options.overrides.empty()) {
    checkOptions([&] { e.config = config::loadConfigOrPreset(name, options.overrides); });
  }

  TrackerConfig& tracker = e.config.tracker;
  if (options.threads >= 0) tracker.threads = options.threads;
  if (!options.groups.empty()) {
    tracker.monolithic_groups = false;
    tracker.groups.clear();
    if (options.groups == "all") {
      tracker.monolithic_groups = true;
    } else if (options.groups != "per-class") {
      checkOptions([&] { tracker.groups = ClassGroups::parseSpecs(options.groups); });
    }
  }

  const bool mode_given = !options.mode.empty();
  if (mode_given) {
    e.mode_names = splitList(options.mode);
    if (e.mode_names.empty()) throw UsageError("--mode needs at least one mode");
    if (e.mode_names.size() > 1 && !mode_list) throw UsageError("--mode takes one mode here (got '" + options.mode + "')");
    for (const auto& m : e.mode_names) checkOptions([&] { e.modes.push_back(parseTrackerMode(m)); });
  } else {
    e.modes = {e.config.mode};
    e.mode_names = {toString(e.config.mode)};
  }
  e.config.mode = e.modes.front();

  for (const TrackerMode mode : e.modes) {
    if (mode == TrackerMode::Monolithic && !options.groups.empty() && options.groups != "all") {
      throw UsageError("--groups conflicts with " +
                       std::string(mode_given ? "--mode monolithic" : "the configuration's mode monolithic") +
                       " (which is one group of every class)");
    }
    validate(e.tracker(mode));
    if (mode == TrackerMode::Monolithic) {
      if (std::string note = monolithicNote(e.config.tracker); !note.empty()) e.notes.push_back(std::move(note));
    }
  }
  return e;
}

}  // namespace cort::app
