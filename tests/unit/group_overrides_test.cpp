// Per-group parameters: the three YAML forms of `groups`, `--set groups.<name>...` on top of every
// form, the errors, the modes, and that a group's parameters reach that group's solver only.

#include <gtest/gtest.h>

#include <string>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/tracker/config_keys.hpp"
#include "cort/tracker/tracker.hpp"
#include "support/thrown_message.hpp"

namespace cort {
namespace {

using config::CortConfig;
using config::parseConfig;
using config::toYaml;

std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return cort::testing::thrownMessage<config::ConfigError>([&] { parseConfig(yaml, "test.yaml", overrides); });
}

// The named group's effective parameters.
TrackerConfig paramsOf(const TrackerConfig& c, const std::string& group) {
  const ClassNames names(c.classes);
  return groupConfig(c, findClassGroup(makeClassGroups(c, names), names, group));
}

std::string describeGroups(const TrackerConfig& c) { return makeClassGroups(c, ClassNames(c.classes)).describe(); }

TEST(GroupOverrides, TheListAndMappingFormsSayTheSame) {
  const CortConfig list = parseConfig(R"(
classes: [Car, Van, Pedestrian, Cyclist]
groups:
  - {name: vehicles, classes: [Car, Van], stage1: {max_cost: 0.9}}
  - {name: Pedestrian, track: {out_patience: 40}, motion: {std_position: 0.1}}
)",
                                      "list.yaml");
  const CortConfig mapping = parseConfig(R"(
classes: [Car, Van, Pedestrian, Cyclist]
groups:
  Pedestrian: {track: {out_patience: 40}, motion: {std_position: 0.1}}
  vehicles: {classes: [Car, Van], stage1: {max_cost: 0.9}}
)",
                                         "mapping.yaml");
  for (const CortConfig* c : {&list, &mapping}) {
    const TrackerConfig& t = c->tracker;
    // An entry without classes is the class's own group: it keeps its place in class order.
    EXPECT_EQ(describeGroups(t), "vehicles | Pedestrian | Cyclist");
    EXPECT_DOUBLE_EQ(paramsOf(t, "vehicles").stage1.max_cost, 0.9);
    EXPECT_EQ(paramsOf(t, "vehicles").lifecycle.out_patience, 30);
    EXPECT_EQ(paramsOf(t, "Pedestrian").lifecycle.out_patience, 40);
    EXPECT_DOUBLE_EQ(paramsOf(t, "Pedestrian").motion.std_position, 0.1);
    EXPECT_DOUBLE_EQ(paramsOf(t, "Pedestrian").stage1.max_cost, 0.7);
    EXPECT_DOUBLE_EQ(paramsOf(t, "Cyclist").stage1.max_cost, 0.7);
    EXPECT_TRUE(paramsOf(t, "Cyclist").group_overrides.empty());
  }
  EXPECT_EQ(toYaml(list), toYaml(mapping));
  EXPECT_EQ(config::configFingerprint(list), config::configFingerprint(mapping));
  // The string form names its groups after their classes, and takes parameters through the mapping.
  const CortConfig string_form = parseConfig("classes: [Car, Van, Pedestrian]\ngroups: Van+Car\n", "s.yaml",
                                             {"groups.Car+Van.stage1.max_cost=0.9"});
  EXPECT_EQ(describeGroups(string_form.tracker), "Car+Van | Pedestrian");
  EXPECT_DOUBLE_EQ(paramsOf(string_form.tracker, "Car+Van").stage1.max_cost, 0.9);
}

TEST(GroupOverrides, PrintedConfigurationShowsThemAndReadsBack) {
  const CortConfig c = parseConfig("classes: [Car, Pedestrian]\n", "t.yaml",
                                   {"groups.Pedestrian.stage1.max_cost=0.9", "groups.Pedestrian.stage1.metric=iou",
                                    "groups.Pedestrian.stage1.max_cost=0.95"});
  const std::string yaml = toYaml(c);
  EXPECT_NE(yaml.find("groups:\n  Pedestrian:\n    stage1:\n      metric: iou\n      max_cost: 0.95\n"),
            std::string::npos)
      << yaml;
  EXPECT_EQ(toYaml(parseConfig(yaml, "again")), yaml);
  EXPECT_EQ(toYaml(parseConfig("classes: [Car, Pedestrian]\ngroups: {}\n", "e")),
            toYaml(parseConfig("classes: [Car, Pedestrian]\n", "d")));
}

TEST(GroupOverrides, SetWorksOnPerClassAllAndStringPresets) {
  // kitti: per-class.
  const CortConfig kitti = config::loadConfigOrPreset("kitti", {"groups.Pedestrian.stage1.max_cost=0.9"});
  EXPECT_DOUBLE_EQ(paramsOf(kitti.tracker, "Pedestrian").stage1.max_cost, 0.9);
  EXPECT_DOUBLE_EQ(paramsOf(kitti.tracker, "Car").stage1.max_cost, 0.86);  // the preset's
  EXPECT_EQ(describeGroups(kitti.tracker), describeGroups(config::loadConfigOrPreset("kitti").tracker));
  // all: the one group is "all".
  const CortConfig all = config::loadConfigOrPreset("kitti", {"groups=all", "groups.all.track.out_patience=5"});
  EXPECT_EQ(describeGroups(all.tracker), "all");
  EXPECT_EQ(paramsOf(all.tracker, "all").lifecycle.out_patience, 5);
  const std::string no_pedestrian =
      errorOf("classes: [Car, Pedestrian]\ngroups: all\n", {"groups.Pedestrian.stage1.max_cost=0.9"});
  EXPECT_NE(no_pedestrian.find("groups.Pedestrian: no class group of that name (groups: all)"), std::string::npos)
      << no_pedestrian;
  // A "Car+Van,Pedestrian" string, and a list.
  const CortConfig string_form = config::loadConfigOrPreset(
      "kitti", {"groups=Car+Van,Pedestrian", "groups.Pedestrian.stage1.max_cost=0.9",
                "groups.Car+Van.track.out_patience=40", "groups.Cyclist.track.in_patience=0"});
  EXPECT_EQ(describeGroups(string_form.tracker), "Car+Van | Pedestrian | Truck | Person | Cyclist | Tram | Misc");
  EXPECT_DOUBLE_EQ(paramsOf(string_form.tracker, "Pedestrian").stage1.max_cost, 0.9);
  EXPECT_EQ(paramsOf(string_form.tracker, "Car+Van").lifecycle.out_patience, 40);
  EXPECT_EQ(paramsOf(string_form.tracker, "Cyclist").lifecycle.in_patience, 0);
  EXPECT_EQ(paramsOf(string_form.tracker, "Truck").lifecycle.out_patience, 25);  // the preset's
  const CortConfig list = parseConfig("classes: [a, b, c]\ngroups: [{name: ab, classes: [a, b]}]\n", "l.yaml",
                                      {"groups.ab.stage2.history=3", "groups.c.stage2.history=4"});
  EXPECT_EQ(describeGroups(list.tracker), "ab | c");
  EXPECT_EQ(paramsOf(list.tracker, "ab").stage2.history, 3);
  EXPECT_EQ(paramsOf(list.tracker, "c").stage2.history, 4);
  // And a whole group through --set.
  const CortConfig added =
      parseConfig("classes: [a, b, c]\n", "a.yaml", {"groups.bc.classes=[b, c]", "groups.bc.stage1.max_cost=1.5"});
  EXPECT_EQ(describeGroups(added.tracker), "bc | a");
  EXPECT_DOUBLE_EQ(paramsOf(added.tracker, "bc").stage1.max_cost, 1.5);
}

TEST(GroupOverrides, AnUnknownGroupIsAnErrorListingTheGroups) {
  const std::string in_file =
      errorOf("classes: [Car, Pedestrian]\ngroups:\n  Pedestrain:\n    stage1: {max_cost: 0.9}\n");
  EXPECT_NE(in_file.find("test.yaml:3: groups.Pedestrain: no class group of that name (groups: Car, Pedestrian)"),
            std::string::npos)
      << in_file;
  const std::string in_list = errorOf("classes: [Car]\ngroups: [{name: bus, track: {out_patience: 3}}]\n");
  EXPECT_NE(in_list.find("groups.bus: no class group of that name (groups: Car)"), std::string::npos) << in_list;
  const std::string joined = errorOf("classes: [Car, Van]\ngroups: Car+Van\n", {"groups.Car.stage1.max_cost=0.9"});
  EXPECT_NE(joined.find("--set groups.Car.stage1.max_cost=0.9: "), std::string::npos) << joined;
  EXPECT_NE(joined.find("class Car is in group Car+Van"), std::string::npos) << joined;
  TrackerConfig code;
  code.classes = {"Car"};
  setGroupParameter(code, "Bus", "stage1.max_cost", 0.9);
  EXPECT_THROW(validate(code), std::invalid_argument);
  code.group_overrides.push_back({"Car", {{"stage1.max_cost", 0.9}}});
  code.group_overrides.erase(code.group_overrides.begin());
  EXPECT_NO_THROW(validate(code));
  code.group_overrides.push_back({"Car", {}});
  EXPECT_THROW(validate(code), std::invalid_argument);  // the same group twice
}

TEST(GroupOverrides, OnlyPerGroupKeysCanBeSetPerGroup) {
  EXPECT_NE(errorOf("classes: [Car]\n", {"groups.Car.assignment.algorithm=hungarian"})
                .find("assignment cannot be set per class group"),
            std::string::npos);
  EXPECT_NE(errorOf("classes: [Car]\n", {"groups.Car.threads=2"}).find("unknown key 'groups.Car.threads'"),
            std::string::npos);
  EXPECT_NE(errorOf("classes: [Car]\n", {"groups.Car.stage1.gate=2"}).find("(known: metric, max_cost)"),
            std::string::npos);
  EXPECT_NE(errorOf("classes: [Car]\ngroups: [{stage1: {max_cost: 0.9}}]\n")
                .find("test.yaml:2: 'groups[0]' needs classes or a name"),
            std::string::npos);
  TrackerConfig code;
  code.classes = {"Car"};
  setGroupParameter(code, "Car", "output.tentative", true);
  EXPECT_THROW(validate(code), std::invalid_argument);
  code.group_overrides[0].parameters = {{"stage2.history", 2.5}};  // a number for an integer
  EXPECT_THROW(validate(code), std::invalid_argument);
}

TEST(GroupOverrides, ModesApplyToEveryGroup) {
  CortConfig c = parseConfig("classes: [Car, Pedestrian]\n", "t.yaml", {"groups.Pedestrian.stage2.enabled=true"});
  applyMode(c.tracker, TrackerMode::IouOnly);
  EXPECT_FALSE(paramsOf(c.tracker, "Pedestrian").stage2.enabled);
  // Monolithic is one group with the top-level parameters: another group's are dropped (and
  // named, for the tools' note); group all's stay.
  CortConfig m = parseConfig("classes: [Car, Pedestrian]\nstage1: {max_cost: 0.7}\n", "t.yaml",
                             {"groups.Pedestrian.stage1.max_cost=0.9"});
  EXPECT_EQ(monolithicDropsOverrides(m.tracker), std::vector<std::string>{"Pedestrian"});
  applyMode(m.tracker, TrackerMode::Monolithic);
  EXPECT_NO_THROW(validate(m.tracker));
  EXPECT_TRUE(m.tracker.group_overrides.empty());
  EXPECT_EQ(paramsOf(m.tracker, "all").stage1.max_cost, 0.7);
  CortConfig a = parseConfig("classes: [Car, Pedestrian]\ngroups: all\n", "t.yaml", {"groups.all.stage1.max_cost=0.9"});
  EXPECT_TRUE(monolithicDropsOverrides(a.tracker).empty());
  applyMode(a.tracker, TrackerMode::Monolithic);
  EXPECT_EQ(paramsOf(a.tracker, "all").stage1.max_cost, 0.9);
}

// Two objects, a car and a pedestrian far apart, each jumping 6 px right (boxes 10 px wide)
// between frames 1 and 2: 1 - CIoU is about 0.85, above the default gate of 0.7.
std::vector<Frame> jumpScene() {
  std::vector<Frame> frames(2);
  for (int f = 0; f < 2; ++f) {
    frames[static_cast<std::size_t>(f)].number = f + 1;
    frames[static_cast<std::size_t>(f)].detections = {{0, 0.9f, Box::fromXywh(100 + 6 * f, 100, 10, 20)},
                                                      {1, 0.9f, Box::fromXywh(500 + 6 * f, 100, 10, 20)}};
  }
  return frames;
}

// Per class: whether frame 2's track is frame 1's (the jump was matched).
std::vector<bool> continued(Tracker& tracker) {
  const auto frames = jumpScene();
  std::vector<std::uint64_t> first(2, 0);
  for (const TrackReport& r : tracker.step(frames[0]).tracks) first[static_cast<std::size_t>(r.class_id)] = r.id;
  std::vector<bool> out(2, false);
  for (const TrackReport& r : tracker.step(frames[1]).tracks) {
    if (r.state != TrackState::Deleted && r.id == first[static_cast<std::size_t>(r.class_id)])
      out[static_cast<std::size_t>(r.class_id)] = true;
  }
  return out;
}

TEST(GroupOverrides, AGroupsParametersChangeThatGroupsSolverOnly) {
  TrackerConfig c;
  c.classes = {"Car", "Pedestrian"};
  {
    Tracker plain(c);
    EXPECT_EQ(continued(plain), (std::vector<bool>{false, false}));
  }
  setGroupParameter(c, "Pedestrian", "stage1.max_cost", 0.9);
  Tracker tracker(c);
  EXPECT_EQ(continued(tracker), (std::vector<bool>{false, true}));
  // A fresh local solver (what a failed-over remote group gets) has the group's parameters too.
  Tracker replaced(c);
  replaced.replaceGroupSolver(1, replaced.makeLocalSolver(1));
  replaced.replaceGroupSolver(0, replaced.makeLocalSolver(0));
  EXPECT_EQ(continued(replaced), (std::vector<bool>{false, true}));
  // The other way round, and from YAML.
  const CortConfig loaded = parseConfig("classes: [Car, Pedestrian]\n", "t.yaml", {"groups.Car.stage1.max_cost=0.9"});
  Tracker car(loaded.tracker);
  EXPECT_EQ(continued(car), (std::vector<bool>{true, false}));
}

TEST(GroupOverrides, AGroupsScoreThresholdsApplyToItsDetectionsOnly) {
  TrackerConfig c;
  c.classes = {"Car", "Pedestrian"};
  c.min_score = 0.5;
  setGroupParameter(c, "Pedestrian", "detection.min_score", 0.2);
  Tracker tracker(c);
  Frame f;
  f.number = 1;
  f.detections = {{0, 0.3f, Box::fromXywh(0, 0, 10, 10)}, {1, 0.3f, Box::fromXywh(100, 0, 10, 10)}};
  const FrameResult& r = tracker.step(f);
  EXPECT_EQ(r.ignored_detections, 1);  // the car
  ASSERT_EQ(r.tracks.size(), 1u);
  EXPECT_EQ(r.tracks[0].class_id, 1);
  // Recovery on in one group: its low scorers reach its solver as candidates; the other group's are ignored.
  TrackerConfig rc;
  rc.classes = {"Car", "Pedestrian"};
  rc.min_score = 0.5;
  setGroupParameter(rc, "Car", "recovery.enabled", true);
  setGroupParameter(rc, "Car", "recovery.min_score", 0.1);
  Tracker recovering(rc);
  const FrameResult& low = recovering.step(f);
  EXPECT_EQ(low.ignored_detections, 1);  // the pedestrian; the car is a recovery candidate
  EXPECT_TRUE(low.tracks.empty());       // and candidates never start tracks
}

}  // namespace
}  // namespace cort
