#pragma once
// Where a process finds its configuration, one order for every CORT binary (docs/operating.md,
// "Configuration search order"):
//   1. the command line: -c NAME_OR_FILE
//   2. the environment: the kind's variable ($CORT_CONFIG for the tracker configuration,
//      $CORT_DETECTOR_CONFIG, $CORT_REID_CONFIG), when set and not empty
//   3. the configuration directory's file for the kind (tracker.yaml, detector.yaml, reid.yaml),
//      when it exists; the directory is $CORT_CONFIG_DIR, else the installed sysconfdir's cort/
//      (/etc/cort for an install to /usr; configDirectory())
//   4. none of them: the built-in default (the default preset, or the key table's defaults)
// A name from 1 or 2 is, in this order: a file of that path; for a relative name, the file NAME or
// NAME.yaml in the directory's folder for the kind (the directory itself for the tracker
// configuration, detector/ and reid/ for the others, where the installed presets are); a
// compiled-in preset of that name. A name that is none of them is a config::ConfigError that
// names where the name came from and every place tried.

#include <string>
#include <vector>

namespace cort::app {

// One kind of configuration file: its variable, its file in the directory, and its folder there.
struct ConfigKind {
  std::string variable;             // e.g. "CORT_CONFIG"
  std::string default_file;         // e.g. "tracker.yaml", in configDirectory()
  std::string folder;               // "" (the directory itself) or e.g. "detector"
  std::vector<std::string> presets; // the names that are compiled-in presets
};

// The tracker configuration (cort-tracker, cort-track, cort-replay, cort-solver's own, ...),
// cort-detector's and cort-reid's. cort-detector's presets are the tracker's: such a name sets
// only its class table.
ConfigKind trackerConfigKind();
ConfigKind detectorConfigKind();
ConfigKind reidConfigKind();

// $CORT_CONFIG_DIR when set and not empty, else the installed sysconfdir's cort/ folder.
std::string configDirectory();

struct ConfigLocation {
  std::string path;    // the file to read; empty for a preset or the built-in default
  std::string preset;  // the compiled-in preset's name; empty otherwise
  std::string origin;  // where the choice came from: "-c", "$CORT_CONFIG", the directory's file;
                       // empty: nothing was given (the built-in default)
  bool isDefault() const { return origin.empty(); }
};

// "; without -c: $VARIABLE, then DIR/FILE (docs/operating.md)", for a --config help text.
std::string searchOrderHelp(const ConfigKind& kind);

// Steps 1-4 above for `flag` (the -c value, empty when not given).
ConfigLocation locateConfig(const std::string& flag, const ConfigKind& kind);

}  // namespace cort::app
