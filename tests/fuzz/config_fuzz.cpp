// The YAML configuration loader (cort_config), as every CLI's --config FILE and --set KEY=VALUE
// use it: the input is the YAML file, then optionally up to three --set overrides, each after a
// NUL byte. An accepted configuration must also be usable and canonical: its class groups and
// every group's parameters build, and toYaml reads back to the same text and fingerprint.

#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "fuzz_input.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = cort::fuzz::splitParts(data, size, 4);
  const std::string yaml(parts[0]);
  const std::vector<std::string> overrides(parts.begin() + 1, parts.end());
  cort::config::CortConfig config;
  try {
    config = cort::config::parseConfig(yaml, "<fuzz>", overrides);
  } catch (const cort::config::ConfigError&) {
    return 0;
  }
  // validate() passed, so these must not throw: an exception here ends the run as a finding.
  const cort::ClassNames classes(config.tracker.classes);
  const cort::ClassGroups groups = cort::makeClassGroups(config.tracker, classes);
  for (const cort::ClassGroup& group : groups.groups()) (void)cort::groupConfig(config.tracker, group);

  const std::string canonical = cort::config::toYaml(config);
  cort::config::CortConfig again;
  try {
    again = cort::config::parseConfig(canonical, "<toYaml>");
  } catch (const cort::config::ConfigError& e) {
    std::fprintf(stderr, "toYaml output refused: %s\n--- toYaml:\n%s", e.what(), canonical.c_str());
    cort::fuzz::expect(false, "toYaml reads back");
  }
  cort::fuzz::expect(cort::config::toYaml(again) == canonical, "toYaml reads back to itself");
  cort::fuzz::expect(cort::config::configFingerprint(again) == cort::config::configFingerprint(config),
                     "the fingerprint survives toYaml");
  return 0;
}
