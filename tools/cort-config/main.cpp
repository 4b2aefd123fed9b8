// cort-config: what the configuration key tables generate (the tracker's, cort/tracker/
// config_keys.hpp; cort-detector's and cort-reid's, cort/config/service_option_tables.hpp), and a
// check of one tracker configuration.
//
//   cort-config reference [PROGRAM] [--update README]   a Markdown key reference (deploy/config/README.md)
//   cort-config schema [PROGRAM]                        a JSON schema (deploy/config/*.schema.json)
//   cort-config check -c NAME_OR_FILE [--set KEY=VALUE]...
//                                             validates, prints the effective YAML and its fingerprint

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cort/app/config_search.hpp"
#include "cort/app/effective_config.hpp"
#include "cort/app/output_file.hpp"
#include "cort/config/config_reference.hpp"
#include "cort/config/service_option_tables.hpp"
#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"

namespace {

constexpr const char* kDescription = R"(cort-config: the configurations' key references, JSON schemas and check.

Everything here is made from one table of keys per configuration: the tracker's
(common/core/src/tracker/config_keys.cpp), cort-detector's and cort-reid's
(common/config/src/detector_option_table.cpp, reid_option_table.cpp). Each table gives its
reader and writer, the validation, its part of deploy/config/README.md and its schema
(deploy/config/cort-config.schema.json, cort-detector.schema.json, cort-reid.schema.json).
PROGRAM is cort-tracker (the default), cort-detector or cort-reid. After changing a table:
  cort-config reference [PROGRAM] --update deploy/config/README.md
  cort-config schema [PROGRAM] > deploy/config/<its schema file>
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
  if (config.mode == cort::TrackerMode::Monolithic) {
    if (const std::string note = cort::app::monolithicNote(effective); !note.empty()) std::cerr << "cort-config: " << note << "\n";
  }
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
  std::string program = "cort-tracker";
  const auto programs = CLI::IsMember({"cort-tracker", "cort-detector", "cort-reid"});
  CLI::App* reference = app.add_subcommand("reference", "Print the Markdown key reference");
  reference->add_option("PROGRAM", program, "Whose configuration: cort-tracker, cort-detector or cort-reid")
      ->capture_default_str()->check(programs);
  reference->add_option("--update", update,
                        "Instead, rewrite the generated part of this README (between its reference markers) in place");

  CLI::App* schema = app.add_subcommand("schema", "Print the JSON schema of the configuration files");
  schema->add_option("PROGRAM", program, "Whose configuration: cort-tracker, cort-detector or cort-reid")
      ->capture_default_str()->check(programs);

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
    const cort::config::OptionTable* table = program == "cort-detector" ? &cort::config::detectorOptionTable()
                                             : program == "cort-reid"   ? &cort::config::reidOptionTable()
                                                                        : nullptr;
    if (*reference) {
      if (update.empty()) {
        std::cout << (table ? cort::config::optionsReferenceMarkdown(*table) : cort::config::keyReferenceMarkdown());
      } else {
        const std::string before = readFile(update);
        const std::string after =
            table ? cort::config::withOptionsReference(*table, before) : cort::config::withKeyReference(before);
        if (after != before) cort::app::writeFile(update, [&](std::ostream& out) { out << after; });
        std::cerr << "cort-config: " << update << (after == before ? " is up to date\n" : " updated\n");
      }
    } else if (*schema) {
      std::cout << (table ? cort::config::optionsSchemaJson(*table) : cort::config::configSchemaJson());
    } else if (*check_command) {
      // Named as every binary names it: a file, the configuration directory's, or a preset.
      const cort::app::ConfigLocation where = cort::app::locateConfig(config_name, cort::app::trackerConfigKind());
      check(where.path.empty() ? where.preset : where.path, overrides);
    }
    cort::app::flushStandardOutput();  // `cort-config schema > /dev/full` is a failure
  } catch (const std::exception& e) {
    std::cerr << "cort-config: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
