#pragma once
// The options CORT's processes share, declared once. Each tool picks the ones it takes; an option
// means the same in every tool that takes it. --version is always added.
//
//   -c,--config FILE|PRESET   the configuration (effective_config.hpp); none: the default preset
//   --set KEY=VALUE           override a configuration key (repeatable)
//   -g,--groups SPEC          class groups: per-class, all, or e.g. 'Car+Van+Truck,Pedestrian'
//   -m,--mode MODE            cort, monolithic or iou-only
//   -t,--threads N            worker threads; 0 = one per core
//   --print-config            print the effective configuration and exit
//   --domain N                DDS domain id 0..232 (else $CORT_DOMAIN_ID, else 0)
//   --security DIR            DDS Security profile directory (else $CORT_SECURITY, else none)
//   --busy-poll               wait for DDS input by polling instead of sleeping
//   -q,--quiet                fewer lines (what each tool drops is in its help)
//   --stats FILE              write the run's summary as JSON (stats_file.hpp)
//   --health-period S         seconds between cort/health samples; 0 = none (cort/dds health.hpp)
//
// A tool whose option needs a more specific help text sets it after adding them:
//   app.get_option("--quiet")->description("Only the summary line");

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace cort::app {

struct CommonOptions {
  std::string config;                  // empty: the default preset (defaultPreset())
  std::vector<std::string> overrides;  // --set, in order
  std::string groups;                  // empty: the configuration's
  std::string mode;                    // empty: the configuration's `mode`
  int threads = -1;                    // -1: the configuration's `threads`
  int domain = -1;                     // -1: $CORT_DOMAIN_ID, else 0 (resolved by cort_dds)
  std::string security;                // empty: $CORT_SECURITY, else unsecured (resolved by cort_dds)
  bool busy_poll = false;
  bool quiet = false;
  bool print_config = false;
  std::string stats_path;              // empty: no --stats
  double health_period_s = kDefaultHealthPeriod;  // --health-period; 0: no health published
  static constexpr double kDefaultHealthPeriod = 1.0;
};

// Which options a tool takes: a bitwise or.
enum CommonOption : unsigned {
  kConfig = 1u << 0,
  kSet = 1u << 1,
  kGroups = 1u << 2,
  kMode = 1u << 3,
  kThreads = 1u << 4,
  kPrintConfig = 1u << 5,
  kDomain = 1u << 6,
  kBusyPoll = 1u << 7,
  kQuiet = 1u << 8,
  kStats = 1u << 9,
  kSecurity = 1u << 10,
  kHealth = 1u << 11,
  // What building a tracker configuration takes (effectiveConfig()).
  kTrackerConfig = kConfig | kSet | kGroups | kMode | kThreads | kPrintConfig,
};

// Adds the options in `which` (and --version) to `app`, storing into `options`.
void addCommonOptions(CLI::App& app, CommonOptions& options, unsigned which);

// --version alone: prints "<tool> <version>" and exits 0. For tools without common options.
void addVersionFlag(CLI::App& app);

// --wait-subscribers N (0..1000) and --wait-timeout S, the start-up wait of a publishing tool
// (cort-replay, cort-detector): N matched readers, at most S seconds, then it publishes anyway.
void addSubscriberWaitOptions(CLI::App& app, int& subscribers, double& timeout_s);

// The items of a comma list ("a,b,,c": a, b, c), as --mode, --sequences and --remote-groups take.
std::vector<std::string> splitList(const std::string& list);

}  // namespace cort::app
