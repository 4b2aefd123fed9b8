#include "cort/app/effective_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "cort/app/run_main.hpp"
#include "integration/run_command.hpp"

namespace {

using cort::TrackerMode;
using cort::app::CommonOptions;
using cort::app::effectiveConfig;
using cort::app::InputFormat;
using cort::app::UsageError;

CommonOptions withConfig(const std::string& config) {
  CommonOptions o;
  o.config = config;
  return o;
}

TEST(EffectiveConfig, OneDefaultPresetRuleAndWhetherMinusCWasGiven) {
  EXPECT_EQ(cort::app::defaultPreset(InputFormat::Mot), "mot");
  for (const InputFormat f : {InputFormat::Auto, InputFormat::Kitti, InputFormat::PointRcnn})
    EXPECT_EQ(cort::app::defaultPreset(f), "kitti");

  const auto mot = effectiveConfig(CommonOptions{}, InputFormat::Mot);
  EXPECT_TRUE(mot.default_config);
  EXPECT_EQ(mot.source, "preset mot");
  EXPECT_EQ(mot.config.tracker.classes, std::vector<std::string>{"pedestrian"});
  const auto none = effectiveConfig(CommonOptions{});  // a process without input: kitti
  EXPECT_TRUE(none.default_config);
  EXPECT_EQ(none.source, "preset kitti");
  const auto given = effectiveConfig(withConfig("kitti"), InputFormat::Mot);
  EXPECT_FALSE(given.default_config);
  EXPECT_EQ(given.source, "preset kitti");
}

TEST(EffectiveConfig, AFileIsReadAndItsPathIsTheSource) {
  const auto dir = cort::testing::scratchDir("effective-config");
  cort::testing::writeFile(dir / "c.yaml", "classes: [a, b]\nthreads: 3\n");
  const auto e = effectiveConfig(withConfig((dir / "c.yaml").string()));
  EXPECT_EQ(e.source, (dir / "c.yaml").string());
  EXPECT_EQ(e.config.tracker.threads, 3);
  EXPECT_THROW(effectiveConfig(withConfig((dir / "missing.yaml").string())), cort::config::ConfigError);
  cort::testing::writeFile(dir / "bad.yaml", "classes: [a]\ntrack:\n  in_patiense: 3\n");
  EXPECT_THROW(effectiveConfig(withConfig((dir / "bad.yaml").string())), cort::config::ConfigError);
}

TEST(EffectiveConfig, SetThenThreadsThenGroups) {
  CommonOptions o = withConfig("synthetic");
  o.overrides = {"threads=5", "track.out_patience=21"};
  EXPECT_EQ(effectiveConfig(o).config.tracker.threads, 5);
  EXPECT_EQ(effectiveConfig(o).config.tracker.lifecycle.out_patience, 21);
  o.threads = 2;  // -t wins over --set threads
  EXPECT_EQ(effectiveConfig(o).config.tracker.threads, 2);

  o.groups = "all";
  EXPECT_TRUE(effectiveConfig(o).config.tracker.monolithic_groups);
  o.groups = "Car+Cyclist,Pedestrian";
  const auto grouped = effectiveConfig(o).config.tracker;
  EXPECT_FALSE(grouped.monolithic_groups);
  ASSERT_EQ(grouped.groups.size(), 2u);
  EXPECT_EQ(grouped.groups[0].classes, (std::vector<std::string>{"Car", "Cyclist"}));
  o.groups = "per-class";
  EXPECT_TRUE(effectiveConfig(o).config.tracker.groups.empty());
}

TEST(EffectiveConfig, BadOptionsAreUsageErrors) {
  CommonOptions o = withConfig("synthetic");
  o.overrides = {"track.no_such_key=1"};
  EXPECT_THROW(effectiveConfig(o), UsageError);  // the file itself is fine: it is the --set
  o.overrides = {"no equals sign"};
  EXPECT_THROW(effectiveConfig(o), UsageError);
  o = withConfig("synthetic");
  o.mode = "fastest";
  EXPECT_THROW(effectiveConfig(o), UsageError);
  o.mode = "cort,iou-only";
  EXPECT_THROW(effectiveConfig(o), UsageError);  // one mode unless the tool compares modes
  o.mode = "monolithic";
  o.groups = "Car+Cyclist,Pedestrian";
  EXPECT_THROW(effectiveConfig(o), UsageError);  // conflicts with one group of every class
  o.groups = "all";
  EXPECT_NO_THROW(effectiveConfig(o));
  o.groups = "Car+";
  o.mode.clear();
  EXPECT_THROW(effectiveConfig(o), UsageError);  // a malformed group spec
}

TEST(EffectiveConfig, ModesAppliedPerTrackerAndPrintableReloads) {
  CommonOptions o = withConfig("synthetic");
  o.mode = "cort,iou-only,monolithic";
  const auto e = effectiveConfig(o, InputFormat::Auto, /*mode_list=*/true);
  ASSERT_EQ(e.modes.size(), 3u);
  EXPECT_EQ(e.mode_names[1], "iou-only");
  EXPECT_TRUE(e.tracker(TrackerMode::Cort).stage2.enabled);
  EXPECT_FALSE(e.tracker(TrackerMode::IouOnly).stage2.enabled);
  EXPECT_TRUE(e.tracker(TrackerMode::Monolithic).monolithic_groups);
  EXPECT_EQ(e.config.mode, TrackerMode::Cort);

  o.mode = "iou-only";
  const auto single = effectiveConfig(o);
  const std::string yaml = cort::config::toYaml(single.printable());
  const auto again = cort::config::parseConfig(yaml, "printed");
  EXPECT_EQ(again.mode, TrackerMode::IouOnly);
  EXPECT_EQ(cort::config::toYaml(again), yaml);

  // Without -m: the configuration's own mode.
  const auto fallback = effectiveConfig(withConfig("synthetic"));
  EXPECT_EQ(fallback.modes, std::vector<TrackerMode>{TrackerMode::Cort});
  EXPECT_EQ(fallback.mode_names, std::vector<std::string>{"cort"});
}

}  // namespace
