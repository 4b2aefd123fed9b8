// Inputs the fuzz targets (tests/fuzz) found mishandled, each with the behaviour it gets now:
// a clear error naming the file and line, never another exception, a crash or a broken value.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/config/tracker_config_yaml.hpp"

namespace cort {
namespace {

std::string configErrorOf(const std::string& yaml, const std::vector<std::string>& overrides) {
  try {
    config::parseConfig(yaml, "f.yaml", overrides);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

// config_fuzz: a --set on a file that is a scalar or a list escaped as YAML::BadSubscript
// ("operator[] call on a scalar"), naming neither the file nor the line.
TEST(FuzzFindings, SetOnAFileThatIsNoMappingIsAConfigError) {
  EXPECT_EQ(configErrorOf("x", {"classes=[a]"}), "f.yaml:1: the configuration must be a mapping");
  EXPECT_EQ(configErrorOf("\n- a\n", {"track.in_patience=2"}), "f.yaml:2: the configuration must be a mapping");
  EXPECT_EQ(configErrorOf("x", {}), "f.yaml:1: the configuration must be a mapping");
}

}  // namespace
}  // namespace cort
