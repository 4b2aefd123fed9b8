// The configuration search order every binary shares (cort/app/config_search.hpp): -c, then the
// kind's environment variable, then the configuration directory's file, then the built-in
// default; a name is a file, the directory's NAME or NAME.yaml, or a preset; errors name the
// origin and every place tried. The process-level cases run cort-track and cort-config.
#include "cort/app/config_search.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cort/app/effective_config.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "integration/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using cort::app::locateConfig;
using cort::app::trackerConfigKind;

// Sets a variable for one test and puts back what tests/support/hermetic_config_search.cpp set.
class ScopedVariable {
 public:
  ScopedVariable(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedVariable() {
    if (had_) ::setenv(name_, old_.c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

// A configuration directory with a site default (tracker.yaml), a named file (site.yaml), and
// detector/ and reid/ files.
fs::path makeConfigDir(const std::string& name) {
  const fs::path dir = cort::testing::scratchDir(name);
  cort::testing::writeFile(dir / "tracker.yaml", "classes: [from-dir-default]\n");
  cort::testing::writeFile(dir / "site.yaml", "classes: [from-site]\n");
  cort::testing::writeFile(dir / "detector" / "cam.yaml", "backend: motion\n");
  cort::testing::writeFile(dir / "reid.yaml", "backend: hsv-stripes\n");
  return dir;
}

TEST(ConfigSearch, FlagThenVariableThenDirectoryFileThenDefault) {
  const fs::path dir = makeConfigDir("config-search-order");
  const ScopedVariable config_dir("CORT_CONFIG_DIR", dir.string());
  EXPECT_EQ(cort::app::configDirectory(), dir.string());

  // 3: the directory's tracker.yaml.
  auto where = locateConfig("", trackerConfigKind());
  EXPECT_EQ(where.path, (dir / "tracker.yaml").string());
  EXPECT_EQ(where.origin, (dir / "tracker.yaml").string());
  EXPECT_FALSE(where.isDefault());
  {
    // 2: the variable wins over the directory's file; a bare name is the directory's NAME.yaml.
    const ScopedVariable variable("CORT_CONFIG", "site");
    where = locateConfig("", trackerConfigKind());
    EXPECT_EQ(where.path, (dir / "site.yaml").string());
    EXPECT_EQ(where.origin, "$CORT_CONFIG");
    // 1: the flag wins over both; a preset name with no such file is the preset.
    where = locateConfig("mot", trackerConfigKind());
    EXPECT_EQ(where.path, "");
    EXPECT_EQ(where.preset, "mot");
    EXPECT_EQ(where.origin, "-c");
  }
  // 4: nothing anywhere is the built-in default.
  fs::remove(dir / "tracker.yaml");
  EXPECT_TRUE(locateConfig("", trackerConfigKind()).isDefault());
  // An empty variable is not set.
  const ScopedVariable empty("CORT_CONFIG", "");
  EXPECT_TRUE(locateConfig("", trackerConfigKind()).isDefault());
}

TEST(ConfigSearch, ANameIsAFileThenTheDirectorysThenAPreset) {
  const fs::path dir = makeConfigDir("config-search-names");
  const ScopedVariable config_dir("CORT_CONFIG_DIR", dir.string());
  // A path that exists is read as it is, even when a preset has its name's stem.
  cort::testing::writeFile(dir / "elsewhere" / "kitti", "classes: [a]\n");
  EXPECT_EQ(locateConfig((dir / "elsewhere" / "kitti").string(), trackerConfigKind()).path,
            (dir / "elsewhere" / "kitti").string());
  // NAME.yaml given with its extension, and NAME without: both the directory's.
  EXPECT_EQ(locateConfig("site.yaml", trackerConfigKind()).path, (dir / "site.yaml").string());
  // The directory's file shadows the compiled-in preset of the same name (an edited install).
  cort::testing::writeFile(dir / "kitti.yaml", "classes: [edited]\n");
  EXPECT_EQ(locateConfig("kitti", trackerConfigKind()).path, (dir / "kitti.yaml").string());
  // The detector's names are in detector/; a tracker preset's name is still a preset there.
  EXPECT_EQ(locateConfig("cam", cort::app::detectorConfigKind()).path, (dir / "detector" / "cam.yaml").string());
  EXPECT_EQ(locateConfig("mot", cort::app::detectorConfigKind()).preset, "mot");
  // cort-reid's default file; it has no presets.
  EXPECT_EQ(locateConfig("", cort::app::reidConfigKind()).path, (dir / "reid.yaml").string());
}

TEST(ConfigSearch, AnUnknownNameSaysWhereItCameFromAndWhatWasTried) {
  const fs::path dir = makeConfigDir("config-search-errors");
  const ScopedVariable config_dir("CORT_CONFIG_DIR", dir.string());
  const ScopedVariable variable("CORT_CONFIG", "nowhere");
  try {
    locateConfig("", trackerConfigKind());
    FAIL() << "no error";
  } catch (const cort::config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nowhere (from $CORT_CONFIG)"), std::string::npos) << what;
    EXPECT_NE(what.find((dir / "nowhere.yaml").string()), std::string::npos) << what;
    EXPECT_NE(what.find("presets: default"), std::string::npos) << what;
  }
  try {
    locateConfig("nowhere", cort::app::reidConfigKind());
    FAIL() << "no error";
  } catch (const cort::config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nowhere (from -c)"), std::string::npos) << what;
    EXPECT_NE(what.find((dir / "reid" / "nowhere.yaml").string()), std::string::npos) << what;
  }
}

TEST(ConfigSearch, EffectiveConfigFollowsItAndKeepsTheOrigin) {
  const fs::path dir = makeConfigDir("config-search-effective");
  const ScopedVariable config_dir("CORT_CONFIG_DIR", dir.string());
  const ScopedVariable variable("CORT_CONFIG", "site");
  const auto e = cort::app::effectiveConfig(cort::app::CommonOptions{});
  EXPECT_FALSE(e.default_config);
  EXPECT_EQ(e.origin, "$CORT_CONFIG");
  EXPECT_EQ(e.source, (dir / "site.yaml").string());
  EXPECT_EQ(e.config.tracker.classes, std::vector<std::string>{"from-site"});
}

// The same order in the processes: cort-track's --print-config, and the exit status and error line
// of a name that is nowhere.
TEST(ConfigSearch, EveryBinaryGetsIt) {
  const fs::path dir = makeConfigDir("config-search-process");
  const std::string env = "CORT_CONFIG_DIR=" + dir.string() + " ";
  const std::string track =
      std::string(CORT_TRACK_BIN) + " " + CORT_SOURCE_DIR + "/deploy/samples/synthetic/detections.txt --print-config";
  auto r = cort::testing::runCommand(env + track);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("classes: [from-dir-default]"), std::string::npos) << r.output;
  r = cort::testing::runCommand(env + "CORT_CONFIG=site " + track);
  EXPECT_NE(r.output.find("classes: [from-site]"), std::string::npos) << r.output;
  r = cort::testing::runCommand(env + "CORT_CONFIG=site " + track + " -c synthetic");
  EXPECT_NE(r.output.find("classes: [Car, Pedestrian, Cyclist]"), std::string::npos) << r.output;
  r = cort::testing::runCommand(env + "CORT_CONFIG=nowhere " + track);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("nowhere (from $CORT_CONFIG): no such configuration file or preset"), std::string::npos)
      << r.output;
  r = cort::testing::runCommand(env + std::string(CORT_CONFIG_BIN) + " check -c site");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("classes: [from-site]"), std::string::npos) << r.output;
}

}  // namespace
