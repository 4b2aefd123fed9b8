#include "cort/app/common_options.hpp"

#include <sstream>

#include <CLI/CLI.hpp>

#include "cort/app/config_search.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/version.hpp"

namespace cort::app {

void addVersionFlag(CLI::App& app) {
  app.set_version_flag("--version", app.get_name() + " " + version(), "Print the version and exit");
}

void addCommonOptions(CLI::App& app, CommonOptions& options, unsigned which) {
  addVersionFlag(app);
  if (which & kConfig)
    app.add_option("-c,--config", options.config,
                   "YAML file or preset name (default, kitti, mot, synthetic, ...)" + searchOrderHelp(trackerConfigKind()));
  if (which & kSet)
    app.add_option("--set", options.overrides, "Override a configuration key, e.g. --set track.out_patience=20 (repeatable)")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false)
        ->take_all();
  if (which & kGroups)
    app.add_option("-g,--groups", options.groups, "Class groups: per-class, all, or e.g. 'Car+Van+Truck,Pedestrian'");
  if (which & kMode)
    app.add_option("-m,--mode", options.mode, "cort, monolithic or iou-only (default: the configuration's `mode`)");
  if (which & kThreads)
    app.add_option("-t,--threads", options.threads, "Worker threads; 0 = one per core (default: config `threads`)")
        ->check(CLI::NonNegativeNumber);
  if (which & kPrintConfig)
    app.add_flag("--print-config", options.print_config, "Print the effective configuration and exit");
  if (which & kDomain)
    app.add_option("--domain", options.domain, "DDS domain id, 0..232 (default: $CORT_DOMAIN_ID, else 0)")
        ->check(CLI::Range(0, 232));
  if (which & kSecurity)
    app.add_option("--security", options.security,
                   "DDS Security profile: a directory of deploy/security/make-security.sh (default: $CORT_SECURITY, else none)")
        ->type_name("DIR");
  if (which & kBusyPoll)
    app.add_flag("--busy-poll", options.busy_poll, "Wait for input by polling, not sleeping: lower latency, one core kept busy");
  if (which & kStats)
    app.add_option("--stats", options.stats_path, "Write the summary as JSON to this file (with the tool and version)")
        ->type_name("FILE");
  if (which & kHealth)
    app.add_option("--health-period", options.health_period_s,
                   "Seconds between this process's samples on cort/health (cort-status shows them); 0 = none")
        ->type_name("S")
        ->capture_default_str()
        ->check(nonNegativeNumber(3600.0));
  if (which & kQuiet) app.add_flag("-q,--quiet", options.quiet, "Fewer lines on the terminal");
}

std::vector<std::string> splitList(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

void addSubscriberWaitOptions(CLI::App& app, int& subscribers, double& timeout_s) {
  app.add_option("--wait-subscribers", subscribers, "Matched readers to wait for before publishing (0 = none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  app.add_option("--wait-timeout", timeout_s, "Seconds to wait for them; then publish anyway")
      ->capture_default_str()
      ->check(seconds());
}

}  // namespace cort::app
