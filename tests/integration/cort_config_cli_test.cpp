// cort-config as a user runs it: the three subcommands, their output and exit codes.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cort/config/config_reference.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "integration/run_command.hpp"

namespace {

using cort::testing::runCommand;

std::string cortConfig(const std::string& args) { return std::string(CORT_CONFIG_BIN) + " " + args; }

TEST(CortConfigCli, CheckPrintsTheEffectiveYamlAndItsFingerprint) {
  const auto r = runCommand(cortConfig("check -c kitti --set groups.Pedestrian.stage1.max_cost=0.9 2>/dev/null"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto expected = cort::config::loadConfigOrPreset("kitti", {"groups.Pedestrian.stage1.max_cost=0.9"});
  EXPECT_EQ(r.output, cort::config::toYaml(expected) + "# fingerprint: " +
                          cort::config::formatFingerprint(cort::config::configFingerprint(expected)) + "\n");
  // The override joins the preset's own Pedestrian keys, in the configuration's section order.
  EXPECT_NE(r.output.find("  Pedestrian:\n    detection:\n      min_score: 0.85\n    stage1:\n      max_cost: 0.9\n"),
            std::string::npos)
      << r.output;
  // The same keys from a file give the same fingerprint.
  const auto dir = cort::testing::scratchDir("cort-config");
  cort::testing::writeFile(dir / "same.yaml", cort::config::toYaml(expected));
  const auto from_file = runCommand(cortConfig("check -c " + (dir / "same.yaml").string()));
  EXPECT_EQ(from_file.output, r.output);
}

TEST(CortConfigCli, CheckFailsOnABadConfigurationWithExitCode1) {
  const auto unknown = runCommand(cortConfig("check -c kitti --set groups.Pedestrain.stage1.max_cost=0.9"));
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("groups.Pedestrain: no class group of that name"), std::string::npos) << unknown.output;
  EXPECT_EQ(runCommand(cortConfig("check -c no-such-preset")).exit_code, 1);
  // Under its own mode: monolithic leaves one group, "all", and says which groups' parameters
  // (the preset's and this one) it does not use.
  const auto mode = runCommand(cortConfig("check -c kitti --set mode=monolithic --set groups.Car.stage1.max_cost=0.9"));
  EXPECT_EQ(mode.exit_code, 0) << mode.output;
  EXPECT_NE(mode.output.find("the parameters of groups Pedestrian, Car are not used"), std::string::npos) << mode.output;
}

TEST(CortConfigCli, ReferenceAndSchemaAreTheGeneratedOnes) {
  const auto reference = runCommand(cortConfig("reference 2>/dev/null"));
  ASSERT_EQ(reference.exit_code, 0);
  EXPECT_EQ(reference.output, cort::config::keyReferenceMarkdown());
  const auto schema = runCommand(cortConfig("schema 2>/dev/null"));
  ASSERT_EQ(schema.exit_code, 0);
  EXPECT_EQ(schema.output, cort::config::configSchemaJson());
  EXPECT_TRUE(nlohmann::json::parse(schema.output).is_object());
  // --update rewrites only the generated part.
  const auto dir = cort::testing::scratchDir("cort-config-ref");
  const std::string stale =
      "intro\n<!-- BEGIN cort-config reference -->\nold\n<!-- END cort-config reference -->\nafter\n";
  cort::testing::writeFile(dir / "README.md", stale);
  ASSERT_EQ(runCommand(cortConfig("reference --update " + (dir / "README.md").string())).exit_code, 0);
  EXPECT_EQ(cort::testing::readFile(dir / "README.md"), cort::config::withKeyReference(stale));
  EXPECT_EQ(runCommand(cortConfig("reference --update " + (dir / "none.md").string())).exit_code, 1);
}

TEST(CortConfigCli, OptionsHelpAndVersion) {
  EXPECT_EQ(runCommand(cortConfig("--help")).exit_code, 0);
  const auto version = runCommand(cortConfig("--version"));
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.output.rfind("cort-config ", 0), 0u) << version.output;
  EXPECT_EQ(runCommand(cortConfig("")).exit_code, 2);       // a subcommand is required
  EXPECT_EQ(runCommand(cortConfig("check")).exit_code, 2);  // -c is required
  EXPECT_EQ(runCommand(cortConfig("check -c kitti --bogus")).exit_code, 2);
}

}  // namespace
