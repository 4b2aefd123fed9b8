// The key table (cort/tracker/config_keys.hpp) against the code and files it stands for: every
// key's default, its field, its YAML round trip, its range and its part in the fingerprint.

#include "cort/tracker/config_keys.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "support/thrown_message.hpp"

namespace cort {
namespace {

using config::CortConfig;
using config::parseConfig;
using config::toYaml;

std::vector<const ConfigKey*> fieldKeys() {
  std::vector<const ConfigKey*> keys;
  for (const ConfigKey& k : configKeys()) {
    if (k.hasField()) keys.push_back(&k);
  }
  return keys;
}

// A value of `key` other than `current`, still within the key's range.
ConfigValue otherValue(const ConfigKey& key, const ConfigValue& current) {
  switch (key.type) {
    case ConfigType::Boolean:
      return !std::get<bool>(current);
    case ConfigType::Integer: {
      const int v = std::get<int>(current);
      return key.max && v + 1 > key.max->value ? v - 1 : v + 1;
    }
    case ConfigType::Number: {
      const double v = std::get<double>(current);
      return key.max ? (v + key.max->value) / 2.0 : v + 0.125;
    }
    case ConfigType::Choice: {
      const auto& c = key.choices;
      const auto at = std::find(c.begin(), c.end(), std::get<std::string>(current));
      return c[static_cast<std::size_t>((at - c.begin() + 1) % static_cast<long>(c.size()))];
    }
    default:
      throw std::logic_error("no other value for " + key.path);
  }
}

// Values just outside the key's range.
std::vector<ConfigValue> outsideValues(const ConfigKey& key) {
  std::vector<ConfigValue> out;
  const bool integer = key.type == ConfigType::Integer;
  const auto value = [&](double v) -> ConfigValue {
    return integer ? ConfigValue(static_cast<int>(v)) : ConfigValue(v);
  };
  if (key.min) out.push_back(value(key.min->inclusive ? key.min->value - (integer ? 1 : 0.5) : key.min->value));
  if (key.max) out.push_back(value(key.max->inclusive ? key.max->value + (integer ? 1 : 0.5) : key.max->value));
  return out;
}

std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return cort::testing::thrownMessage<config::ConfigError>([&] { parseConfig(yaml, "test.yaml", overrides); });
}

// The YAML of one key set to `value`, e.g. "stage1:\n  max_cost: 3.0\n".
std::string yamlOf(const ConfigKey& key, const ConfigValue& value) {
  const std::string text = formatConfigValue(value);
  return key.section().empty() ? key.path + ": " + text + "\n"
                               : key.section() + ":\n  " + key.name() + ": " + text + "\n";
}

TEST(ConfigKeys, EveryKeyIsListedOnceAndDocumented) {
  std::set<std::string> paths;
  for (const ConfigKey& k : configKeys()) {
    EXPECT_TRUE(paths.insert(k.path).second) << k.path << " is listed twice";
    EXPECT_FALSE(k.doc.empty()) << k.path;
    EXPECT_EQ(findConfigKey(k.path), &k);
    bool has_section = k.section().empty();
    for (const ConfigSection& s : configSections()) has_section = has_section || s.name == k.section();
    EXPECT_TRUE(has_section) << k.path << ": its section has no heading";
    if (k.type == ConfigType::Choice) {
      EXPECT_GE(k.choices.size(), 2u) << k.path;
    }
    // The per-group keys are the ones a ClassSolver reads; the run's keys stay shared.
    const std::string s = k.section();
    const bool solver_key =
        s == "detection" || s == "track" || s == "stage1" || s == "stage2" || s == "recovery" || s == "motion";
    EXPECT_EQ(k.per_group, solver_key) << k.path;
  }
  EXPECT_EQ(findConfigKey("track.out_patiense"), nullptr);
  for (const char* special : {"classes", "groups", "mode"}) {
    ASSERT_NE(findConfigKey(special), nullptr) << special;
    EXPECT_FALSE(findConfigKey(special)->hasField()) << special;
  }
}

TEST(ConfigKeys, DefaultsAreTrackerConfigsAndDefaultYamls) {
  const TrackerConfig code;
  const CortConfig file = parseConfig(*config::presetYaml("default"), "default");
  for (const ConfigKey* k : fieldKeys()) {
    EXPECT_EQ(k->defaultText(), formatConfigValue(k->get(code))) << k->path;
    EXPECT_EQ(formatConfigValue(k->get(file.tracker)), k->defaultText()) << k->path << " in deploy/config/default.yaml";
  }
  EXPECT_EQ(findConfigKey("mode")->defaultText(), toString(CortConfig{}.mode));
  EXPECT_EQ(findConfigKey("mode")->defaultText(), toString(file.mode));
  EXPECT_EQ(findConfigKey("groups")->defaultText(), "per-class");
  EXPECT_TRUE(file.tracker.groups.empty() && !file.tracker.monolithic_groups && file.tracker.group_overrides.empty());
  EXPECT_EQ(findConfigKey("classes")->defaultText(), "[object]");  // default.yaml lists road classes instead
}

TEST(ConfigKeys, EachKeyReadsAndWritesItsOwnField) {
  const TrackerConfig defaults;
  for (const ConfigKey* k : fieldKeys()) {
    TrackerConfig c;
    const ConfigValue changed = otherValue(*k, k->get(c));
    k->set(c, changed);
    EXPECT_EQ(k->get(c), changed) << k->path;
    for (const ConfigKey* other : fieldKeys()) {
      if (other == k) continue;
      EXPECT_EQ(other->get(c), other->get(defaults)) << k->path << " also changed " << other->path;
    }
  }
}

TEST(ConfigKeys, SetRejectsValuesOfTheWrongTypeNamingTheKey) {
  TrackerConfig c;
  for (const ConfigKey* k : fieldKeys()) {
    const ConfigValue wrong = k->type == ConfigType::Boolean ? ConfigValue(1) : ConfigValue(true);
    try {
      k->set(c, wrong);
      ADD_FAILURE() << k->path << " took a value of the wrong type";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(k->path), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(findConfigKey("stage1.metric")->set(c, std::string("euclid")), std::invalid_argument);
  findConfigKey("stage1.max_cost")->set(c, 1);  // an int is a number
  EXPECT_EQ(c.stage1.max_cost, 1.0);
}

// A configuration in which every key can take otherValue() and stay valid (recovery on needs
// recovery.min_score <= detection.min_score).
CortConfig roomyConfig() {
  CortConfig c;
  c.tracker.classes = {"Car", "Pedestrian"};
  c.tracker.min_score = 0.5;
  return c;
}

TEST(ConfigKeys, EveryKeyRoundTripsThroughYaml) {
  for (const ConfigKey* k : fieldKeys()) {
    CortConfig c = roomyConfig();
    const ConfigValue changed = otherValue(*k, k->get(c.tracker));
    k->set(c.tracker, changed);
    const std::string yaml = toYaml(c);
    const CortConfig again = parseConfig(yaml, "round-trip");
    EXPECT_EQ(k->get(again.tracker), changed) << k->path << "\n" << yaml;
    EXPECT_EQ(toYaml(again), yaml) << k->path;
    EXPECT_NE(yaml, toYaml(roomyConfig())) << k->path;
  }
}

TEST(ConfigKeys, EveryPerGroupKeyRoundTripsAsAGroupParameter) {
  for (const ConfigKey* k : fieldKeys()) {
    if (!k->per_group) continue;
    CortConfig c = roomyConfig();
    setGroupParameter(c.tracker, "Pedestrian", k->path, otherValue(*k, k->get(c.tracker)));
    const std::string yaml = toYaml(c);
    const CortConfig again = parseConfig(yaml, "round-trip");
    ASSERT_EQ(again.tracker.group_overrides.size(), 1u) << yaml;
    EXPECT_EQ(again.tracker.group_overrides[0].group, "Pedestrian");
    ASSERT_EQ(again.tracker.group_overrides[0].parameters.size(), 1u);
    EXPECT_EQ(again.tracker.group_overrides[0].parameters[0].key, k->path);
    EXPECT_EQ(again.tracker.group_overrides[0].parameters[0].value, c.tracker.group_overrides[0].parameters[0].value);
    EXPECT_EQ(toYaml(again), yaml);
  }
}

TEST(ConfigKeys, EveryRangeIsEnforcedNamingTheKey) {
  int checked = 0;
  for (const ConfigKey* k : fieldKeys()) {
    for (const ConfigValue& bad : outsideValues(*k)) {
      ++checked;
      const std::string message = k->path + " must be " + k->rangeText();
      // In code: validate().
      TrackerConfig c;
      k->set(c, bad);
      try {
        validate(c);
        ADD_FAILURE() << k->path << " = " << formatConfigValue(bad) << " passed validate()";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      }
      // In a file: the error has the line.
      const int line = k->section().empty() ? 1 : 2;
      const std::string in_file = errorOf(yamlOf(*k, bad));
      EXPECT_NE(in_file.find("test.yaml:" + std::to_string(line) + ": " + message), std::string::npos) << in_file;
      // With --set, and as a group's parameter.
      const std::string set = k->path + "=" + formatConfigValue(bad);
      EXPECT_NE(errorOf("", {set}).find("--set " + set + ": test.yaml: " + message), std::string::npos)
          << errorOf("", {set});
      if (k->per_group) {
        const std::string e = errorOf("classes: [Car]\n", {"groups.Car." + set});
        EXPECT_NE(e.find("groups.Car." + message), std::string::npos) << e;
        TrackerConfig g;
        g.classes = {"Car"};
        setGroupParameter(g, "Car", k->path, bad);
        try {
          validate(g);
          ADD_FAILURE() << "groups.Car." << k->path << " = " << formatConfigValue(bad) << " passed validate()";
        } catch (const std::invalid_argument& ex) {
          EXPECT_NE(std::string(ex.what()).find("groups.Car." + message), std::string::npos) << ex.what();
        }
      }
    }
    // The bounds themselves, when inclusive, are fine.
    for (const auto& bound : {k->min, k->max}) {
      if (!bound || !bound->inclusive) continue;
      TrackerConfig c;
      k->set(c,
             k->type == ConfigType::Integer ? ConfigValue(static_cast<int>(bound->value)) : ConfigValue(bound->value));
      EXPECT_NO_THROW(validate(c)) << k->path << " at its bound";
    }
  }
  EXPECT_GE(checked, 15);
}

TEST(ConfigKeys, NumbersMustBeFiniteAndTypesRight) {
  for (const ConfigKey* k : fieldKeys()) {
    const std::string wrong = k->type == ConfigType::Number || k->type == ConfigType::Integer ? "abc" : "[1, 2]";
    const std::string e = errorOf(k->section().empty() ? k->path + ": " + wrong + "\n"
                                                       : k->section() + ": {" + k->name() + ": " + wrong + "}\n");
    EXPECT_NE(e.find("'" + k->path + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("test.yaml:1"), std::string::npos) << e;
    if (k->type == ConfigType::Number) {
      const std::string inf = errorOf(yamlOf(*k, std::numeric_limits<double>::infinity()));
      EXPECT_NE(inf.find(k->path + "' must be finite"), std::string::npos) << inf;
      TrackerConfig c;
      k->set(c, std::nan(""));
      EXPECT_THROW(validate(c), std::invalid_argument) << k->path;
    }
  }
  EXPECT_NE(errorOf("track: {in_patience: 1.5}\n").find("'track.in_patience' must be an integer, got '1.5'"),
            std::string::npos);
}

TEST(ConfigKeys, RecoveryMinScoreMustNotExceedDetectionMinScore) {
  TrackerConfig c;
  c.recovery.enabled = true;
  c.min_score = 0.3;
  c.recovery.min_score = 0.4;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.recovery.enabled = false;  // the rule is recovery's
  EXPECT_NO_THROW(validate(c));
  const std::string e =
      errorOf("classes: [Car, Pedestrian]\ndetection: {min_score: 0.5}\nrecovery: {enabled: true, min_score: 0.2}\n",
              {"groups.Pedestrian.detection.min_score=0.1"});
  EXPECT_NE(e.find("groups.Pedestrian.recovery.min_score must not exceed groups.Pedestrian.detection.min_score"),
            std::string::npos)
      << e;
}

// FNV-1a as specified (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

TEST(ConfigFingerprint, IsFnv1aOfTheCanonicalText) {
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);  // the published test vector
  const CortConfig c = parseConfig(*config::presetYaml("kitti"), "kitti");
  EXPECT_EQ(config::configFingerprint(c), fnv1a(toYaml(c)));
  EXPECT_EQ(config::formatFingerprint(0x00ab), "00000000000000ab");
}

TEST(ConfigFingerprint, EqualConfigurationsHaveEqualFingerprints) {
  for (const auto& name : config::presetNames()) {
    const CortConfig preset = parseConfig(*config::presetYaml(name), name);
    // The same keys in another order, spelling and layout, and the canonical text itself.
    const CortConfig again = parseConfig(toYaml(preset), "again");
    EXPECT_EQ(config::configFingerprint(preset), config::configFingerprint(again)) << name;
  }
  const CortConfig a = parseConfig("stage1: {max_cost: 1}\nclasses: [Car, Van]\ngroups: Van+Car\n", "a");
  const CortConfig b = parseConfig(
      "# another file\nclasses: [Car, Van]\ngroups:\n  - classes: [car, van]\nstage1:\n  metric: ciou\n  max_cost: "
      "1.0\n",
      "b");
  const CortConfig c =
      parseConfig("classes: [Car, Van]\ngroups: {Car+Van: {classes: [Van, Car]}}\n", "c", {"stage1.max_cost=1e0"});
  EXPECT_EQ(toYaml(a), toYaml(b));
  EXPECT_EQ(config::configFingerprint(a), config::configFingerprint(b));
  EXPECT_EQ(config::configFingerprint(a), config::configFingerprint(c));
}

TEST(ConfigFingerprint, DiffersWhenAnyKeyDiffers) {
  const CortConfig base = parseConfig("classes: [Car, Pedestrian]\n", "base");
  std::set<std::uint64_t> seen = {config::configFingerprint(base)};
  const auto expectNew = [&](const CortConfig& c, const std::string& what) {
    EXPECT_TRUE(seen.insert(config::configFingerprint(c)).second) << what << " left the fingerprint unchanged";
  };
  for (const ConfigKey* k : fieldKeys()) {
    CortConfig c = base;
    k->set(c.tracker, otherValue(*k, k->get(c.tracker)));
    expectNew(c, k->path);
    if (k->per_group) {
      CortConfig g = base;
      setGroupParameter(g.tracker, "Pedestrian", k->path, otherValue(*k, k->get(g.tracker)));
      expectNew(g, "groups.Pedestrian." + k->path);
    }
  }
  CortConfig classes = base;
  classes.tracker.classes = {"Car", "Person"};
  expectNew(classes, "classes");
  CortConfig groups = base;
  groups.tracker.monolithic_groups = true;
  expectNew(groups, "groups");
  CortConfig mode = base;
  mode.mode = TrackerMode::IouOnly;
  expectNew(mode, "mode");
}

}  // namespace
}  // namespace cort
