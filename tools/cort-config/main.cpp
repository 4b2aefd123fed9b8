// cort-config: what the configuration key table (cort/tracker/config_keys.hpp) generates, and a
// check of one configuration.
//
//   cort-config reference [--update README]   the Markdown key reference (deploy/config/README.md)
//   cort-config schema                        the JSON schema (deploy/config/cort-config.schema.json)
//   cort-config check -c NAME_OR_FILE [--set KEY=VALUE]...
//                                             validates, prints the effective YAML and its fingerprint

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cort/app/output_file.hpp"
#include "cort/config/config_reference.hpp"
#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"

namespace {

constexpr const char* kDescription = R"(cort-config: the tracker configuration's key reference, JSON schema and check.

Everything here is made from one table of keys (common/core/src/tracker/config_keys.cpp): the
reader and writer every binary uses, the validation, the "## Keys" part of
deploy/config/README.md and deploy/config/cort-config.schema.json. After changing the table:
  cort-config reference --update deploy/config/README.md
  cort-config schema > deploy/config/cort-config.schema.json
(a test fails until both are regenerated).

Exit status: 0 on success, 1 on a bad configuration or file, 2 on bad command-line options.)";

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The loaded configuration, checked under its own mode (mode monolithic leaves one group, "all").
void check(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const cort::config::CortConfig config = cort::config::loadConfigOrPreset(name_or_path, overrides);
  cort::TrackerConfig effective = config.tracker;
  cort::applyMode(effective, config.mode);
  try {
    cort::validate(effective);
  } catch (const std::invalid_argument& e) {
    throw cort::config::ConfigError(name_or_path + ": with mode " + cort::toString(config.mode) + ": " + e.what());
  }
  std::cout << cort::config::toYaml(config)
            << "# fingerprint: " << cort::config::formatFingerprint(cort::config::configFingerprint(config)) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "cort-config");
  app.set_version_flag("--version", std::string("cort-config ") + CORT_VERSION);
  app.require_subcommand(1);

  std::string update;
  CLI::App* reference = app.add_subcommand("reference", "Print the Markdown key reference");
  reference->add_option("--update", update,
                        "Instead, rewrite the generated part of this README (between its cort-config reference "
                        "markers) in place");

  CLI::App* schema = app.add_subcommand("schema", "Print the JSON schema of the configuration files");

  std::string config_name;
  std::vector<std::string> overrides;
  std::string presets;
  for (const auto& n : cort::config::presetNames()) presets += (presets.empty() ? "" : ", ") + n;
  CLI::App* check_command =
      app.add_subcommand("check", "Validate a configuration; print its effective YAML (every key) and fingerprint");
  check_command->add_option("-c,--config", config_name, "A YAML file or a preset (" + presets + ")")->required();
  check_command->add_option("--set", overrides,
                            "KEY=VALUE on top of the configuration, e.g. track.out_patience=20 or "
                            "groups.Pedestrian.stage1.max_cost=0.9 (repeatable; VALUE is YAML)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    if (*reference) {
      if (update.empty()) {
        std::cout << cort::config::keyReferenceMarkdown();
      } else {
        const std::string before = readFile(update);
        const std::string after = cort::config::withKeyReference(before);
        if (after != before) cort::app::writeFile(update, [&](std::ostream& out) { out << after; });
        std::cerr << "cort-config: " << update << (after == before ? " is up to date\n" : " updated\n");
      }
    } else if (*schema) {
      std::cout << cort::config::configSchemaJson();
    } else if (*check_command) {
      check(config_name, overrides);
    }
    cort::app::flushStandardOutput();  // `cort-config schema > /dev/full` is a failure
  } catch (const std::exception& e) {
    std::cerr << "cort-config: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
