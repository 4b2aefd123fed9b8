#pragma once
// The tracker's YAML configuration (deploy/config/README.md documents every key). Reader and
// writer go through the key table (cort/tracker/config_keys.hpp).
//
// Strict on purpose: an unknown or misspelt key, a wrong type or an out-of-range value is an
// error naming the file, line and key, because a silently ignored "out_patiense: 60" is a
// tracker that quietly runs with the default.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cort/tracker/tracker_config.hpp"

namespace cort::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CortConfig {
  TrackerConfig tracker;
  TrackerMode mode = TrackerMode::Cort;  // key `mode`; applied by the caller (a CLI may override)
};

// Throws ConfigError "FILE:LINE: message".
// `overrides` are "key.path=value" strings (the CLIs' --set), applied in order on top of the file;
// the value is YAML, so lists work ("classes=[car, bus]"). "groups.<name>.<key>=value" sets a
// class group's own parameter on top of any `groups` (it is turned into the mapping form first).
// A bad override is reported as "--set key=value: message".
CortConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides = {});
CortConfig parseConfig(const std::string& yaml, const std::string& source = "<config>",
                       const std::vector<std::string>& overrides = {});

// `name_or_path` is a YAML file or, failing that, the name of a compiled-in preset
// (deploy/config/<name>.yaml); an error lists the presets. What every CLI's --config takes.
CortConfig loadConfigOrPreset(const std::string& name_or_path, const std::vector<std::string>& overrides = {});

// The configuration as YAML, every key present, group parameters included: what
// `--print-config` shows. Canonical: it depends on the values only, and reads back to itself.
std::string toYaml(const CortConfig& config);

// 64-bit FNV-1a of toYaml(config): equal configurations have equal fingerprints, however they
// were written (a preset, a file with the same keys, --set). What the tracker publishes so that
// solvers and recorders can check they run its configuration.
std::uint64_t configFingerprint(const CortConfig& config);
std::string formatFingerprint(std::uint64_t fingerprint);  // 16 lower-case hex digits

}  // namespace cort::config
