#include "cort/config/tracker_config_yaml.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "cort/config/presets.hpp"
#include "support/thrown_message.hpp"

namespace cort::config {
namespace {

std::string errorOf(const std::string& yaml) {
  return cort::testing::thrownMessage<ConfigError>([&] { parseConfig(yaml, "test.yaml"); });
}

TEST(Config, EmptyFileIsTheDefaults) {
  const CortConfig c = parseConfig("", "empty.yaml");
  const TrackerConfig d;
  EXPECT_EQ(c.tracker.lifecycle.in_patience, d.lifecycle.in_patience);
  EXPECT_EQ(c.tracker.stage2.history, d.stage2.history);
  EXPECT_EQ(c.mode, TrackerMode::Cort);
}

TEST(Config, ReadsEveryKey) {
  const CortConfig c = parseConfig(R"(
classes: [Car, Van, Pedestrian]
groups:
  - name: vehicles
    classes: [Car, Van]
mode: iou-only
threads: 3
parallel_min_pairs: 50
detection: {min_score: 0.1}
track: {in_patience: 4, out_patience: 12, init_score: 0.6}
stage1: {metric: giou, max_cost: 0.8}
stage2: {enabled: false, history: 7, max_cost: 0.2}
motion: {std_position: 0.1, std_velocity: 0.01, std_measurement: 0.2}
assignment: {algorithm: hungarian, dummy_margin: 2.5}
output: {box: detection, tentative: true, dead_reckoned: true}
)");
  const TrackerConfig& t = c.tracker;
  EXPECT_EQ(t.classes.size(), 3u);
  ASSERT_EQ(t.groups.size(), 1u);
  EXPECT_EQ(t.groups[0].name, "vehicles");
  EXPECT_EQ(c.mode, TrackerMode::IouOnly);
  EXPECT_EQ(t.threads, 3);
  EXPECT_EQ(t.parallel_min_pairs, 50);
  EXPECT_DOUBLE_EQ(t.min_score, 0.1);
  EXPECT_EQ(t.lifecycle.in_patience, 4);
  EXPECT_EQ(t.lifecycle.out_patience, 12);
  EXPECT_DOUBLE_EQ(t.init_score, 0.6);
  EXPECT_EQ(t.stage1.metric, BoxMetric::Giou);
  EXPECT_DOUBLE_EQ(t.stage1.max_cost, 0.8);
  EXPECT_FALSE(t.stage2.enabled);
  EXPECT_EQ(t.stage2.history, 7);
  EXPECT_DOUBLE_EQ(t.motion.std_measurement, 0.2);
  EXPECT_EQ(t.assignment.algorithm, AssignmentKind::Hungarian);
  EXPECT_DOUBLE_EQ(t.assignment.dummy_margin, 2.5);
  EXPECT_EQ(t.output.box, ReportedBox::Detection);
  EXPECT_TRUE(t.output.tentative);
  EXPECT_TRUE(t.output.dead_reckoned);

  // toYaml writes it all back.
  const CortConfig again = parseConfig(toYaml(c), "round-trip");
  EXPECT_EQ(toYaml(again), toYaml(c));
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  const std::string e = errorOf("track:\n  in_patience: 2\n  out_patiense: 60\n");
  EXPECT_NE(e.find("test.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("track.out_patiense"), std::string::npos) << e;
  EXPECT_NE(e.find("out_patience"), std::string::npos) << e;  // lists the known keys
  EXPECT_NE(errorOf("colour: red\n").find("unknown key 'colour'"), std::string::npos);
}

TEST(Config, WrongTypesAndRangesAreErrors) {
  EXPECT_NE(errorOf("track: {in_patience: two}\n").find("track.in_patience"), std::string::npos);
  EXPECT_NE(errorOf("stage1: {metric: euclid}\n").find("expected one of iou"), std::string::npos);
  EXPECT_NE(errorOf("track: {out_patience: 0}\n").find("track.out_patience must be >= 1"), std::string::npos);
  EXPECT_NE(errorOf("stage2: {max_cost: 3}\n").find("stage2.max_cost"), std::string::npos);
  EXPECT_NE(errorOf("stage1: {max_cost: .nan}\n").find("finite"), std::string::npos);
  EXPECT_NE(errorOf("classes: [a, A]\n").find("listed twice"), std::string::npos);
  EXPECT_NE(errorOf("classes: [a, b]\ngroups: a+c\n").find("'c'"), std::string::npos);
  EXPECT_NE(errorOf("track: [1, 2]\n").find("must be a mapping"), std::string::npos);
  EXPECT_NE(errorOf("track: {in_patience: 2\n").find("test.yaml:"), std::string::npos);  // YAML syntax
}

// yaml-cpp keeps both entries of a key given twice; the reader used to take the last one (or merge
// two sections), and to read a file of two documents as its first alone.
TEST(Config, DuplicateKeysSectionsAndDocumentsNameFileAndLine) {
  EXPECT_EQ(errorOf("threads: 2\ntrack:\n  in_patience: 1\n  in_patience: 4\n"),
            "test.yaml:4: duplicate key 'in_patience' (first at line 3)");
  EXPECT_EQ(errorOf("stage1:\n  max_cost: 0.5\nthreads: 1\nstage1:\n  metric: iou\n"),
            "test.yaml:4: duplicate key 'stage1' (first at line 1)");
  EXPECT_EQ(errorOf("threads: 1\nthreads: 1\n"), "test.yaml:2: duplicate key 'threads' (first at line 1)");
  EXPECT_EQ(errorOf("motion: {std_position: 0.1, std_position: 0.2}\n"),
            "test.yaml:1: duplicate key 'std_position' (first at line 1)");
  EXPECT_EQ(errorOf("classes: [a, b]\ngroups:\n  a:\n    track: {in_patience: 1}\n  a:\n    track: {in_patience: 2}\n"),
            "test.yaml:5: duplicate key 'a' (first at line 3)");
  EXPECT_EQ(errorOf("classes: [a]\ngroups:\n  - {name: g, classes: [a], name: h}\n"),
            "test.yaml:3: duplicate key 'name' (first at line 3)");
  EXPECT_EQ(errorOf("threads: 2\n---\nthreads: 3\n"),
            "test.yaml:2: a second YAML document; a configuration is one document");
  EXPECT_EQ(errorOf("threads: 2\n---\n"), "test.yaml:2: a second YAML document; a configuration is one document");
  // One document, explicitly started or ended, is fine.
  EXPECT_EQ(parseConfig("---\nthreads: 2\n...\n", "test.yaml").tracker.threads, 2);
  // In a --set value too (no file line: the value is one line of its own).
  try {
    parseConfig("", "f.yaml", {"motion={std_position: 0.1, std_position: 0.2}"});
    ADD_FAILURE() << "duplicate key in --set accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--set motion={std_position: 0.1, std_position: 0.2}: the value is not valid "
                                     "YAML (value:1: duplicate key 'std_position' (first at line 1))");
  }
  // And in a file on disk, with its name.
  const auto path = std::filesystem::temp_directory_path() / "cort_config_test_duplicate.yaml";
  {
    std::ofstream out(path);
    out << "# comment\ntrack:\n  out_patience: 10\ntrack:\n  out_patience: 20\n";
  }
  try {
    loadConfig(path.string());
    ADD_FAILURE() << "duplicate section accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":4: duplicate key 'track' (first at line 2)");
  }
  std::filesystem::remove(path);
}

TEST(Config, GroupStrings) {
  EXPECT_TRUE(parseConfig("classes: [a, b]\ngroups: all\n").tracker.monolithic_groups);
  EXPECT_EQ(parseConfig("classes: [a, b, c]\ngroups: a+b\n").tracker.groups.size(), 1u);
  EXPECT_TRUE(parseConfig("classes: [a, b]\ngroups: per-class\n").tracker.groups.empty());
}

TEST(Config, ShippedPresetsParseAndMatchTheirFiles) {
  const auto names = presetNames();
  for (const char* expected : {"default", "kitti", "mot"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const auto& name : names) {
    EXPECT_NO_THROW(parseConfig(*presetYaml(name), name)) << name;
  }
  // The compiled-in text is the file in deploy/config (the build embeds it).
  const char* source = CORT_SOURCE_DIR;
  for (const auto& name : names) {
    const auto path = std::filesystem::path(source) / "deploy" / "config" / (name + ".yaml");
    const CortConfig from_file = loadConfig(path.string());
    EXPECT_EQ(toYaml(from_file), toYaml(parseConfig(*presetYaml(name), name))) << name;
  }
}

TEST(Config, DefaultPresetSpellsOutTheBuiltInDefaults) {
  // deploy/config/default.yaml documents the defaults; it must not drift from the code.
  CortConfig file = parseConfig(*presetYaml("default"), "default");
  CortConfig code;
  code.tracker.classes = file.tracker.classes;
  EXPECT_EQ(toYaml(file), toYaml(code));
}

TEST(Config, MissingFileIsAnError) {
  EXPECT_THROW(loadConfig("/nonexistent/cort.yaml"), ConfigError);
}

}  // namespace
}  // namespace cort::config

namespace cort::config {
namespace {

TEST(Config, OverridesApplyOnTopOfTheFile) {
  const CortConfig c = parseConfig("track: {out_patience: 30}\n", "f.yaml",
                                   {"track.out_patience=12", "stage2.enabled=false", "classes=[a, b]", "groups=a+b"});
  EXPECT_EQ(c.tracker.lifecycle.out_patience, 12);
  EXPECT_FALSE(c.tracker.stage2.enabled);
  EXPECT_EQ(c.tracker.classes.size(), 2u);
  EXPECT_EQ(c.tracker.groups.size(), 1u);
  EXPECT_EQ(parseConfig("", "empty", {"offline.max_interpolation_gap=4"}).tracker.offline.max_interpolation_gap, 4);
}

TEST(Config, BadOverridesNameTheOverride) {
  const auto error = [](const std::string& o) {
    try {
      parseConfig("threads: 2\n", "f.yaml", {o});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("track.out_patiense=3").find("--set track.out_patiense=3: "), std::string::npos);
  EXPECT_NE(error("track.out_patiense=3").find("unknown key"), std::string::npos);
  EXPECT_NE(error("nonsense").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(error("track..x=1").find("empty key"), std::string::npos);
  EXPECT_NE(error("threads.x=1").find("not a section"), std::string::npos);
  EXPECT_NE(error("track.in_patience=[").find("not valid YAML"), std::string::npos);
}

}  // namespace
}  // namespace cort::config
