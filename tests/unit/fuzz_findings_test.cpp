// Inputs the fuzz targets (tests/fuzz) found mishandled, each with the behaviour it gets now:
// a clear error naming the file and line, never another exception, a crash or a broken value.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "io_test_support.hpp"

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

// config_fuzz: yaml-cpp's LoadAll never ends on this text; it returns empty documents until
// memory runs out. The configuration reader now asks its parser for two documents at most.
TEST(FuzzFindings, ATextOnWhichYamlLoadAllNeverEndsIsAnError) {
  const std::string text("\x2c\x20\x62\x5d\x0a\x67\x72\x6f\x75\x70\x73\x3a\x20\x02\x61\x2b\x62\x22\x0a\x0a"
                         "grgroupe2.enabled=fals\xe5", 43);
  const std::string error = configErrorOf(text, {});
  EXPECT_EQ(error.rfind("f.yaml:", 0), 0u) << error;
}

// A frame number near INT64_MAX in a KITTI gt or result file was read as it was, and cort-eval
// (no seqmap: the length is the last frame + 1) overflowed adding 1 (UBSan: signed integer
// overflow in kittiFramesInFile). The gt and result readers now reject frames beyond kMaxFrames,
// as the detection readers do.
TEST(FuzzFindings, TrackFilesRejectFramesBeyondTheSupportedMaximum) {
  const io::testing::TempDir dir;
  const std::string tail = " 1 Car 0 0 -10 1 1 10 10 -1 -1 -1 -1000 -1000 -1000 -10\n";
  const std::string kitti = dir.write("kitti.txt", "0" + tail + "9223372036854775807" + tail);
  EXPECT_TRUE(io::testing::throwsParseError([&] { io::readKittiTracks(kitti); }, kitti, 2,
                                            "exceeds the supported maximum of 10000000 frames"));
  EXPECT_EQ(io::readKittiTracks(dir.write("last.txt", "9999999" + tail)).size(), 1u);
  EXPECT_THROW(io::readKittiTracks(dir.write("first-beyond.txt", "10000000" + tail)), io::ParseError);

  const std::string mot = dir.write("mot.txt", "9223372036854775807,1,1,1,10,10,1,-1,-1,-1\n");
  EXPECT_TRUE(io::testing::throwsParseError([&] { io::readMotTracks(mot); }, mot, 1,
                                            "exceeds the supported maximum of 10000000 frames"));
  EXPECT_EQ(io::readMotTracks(dir.write("mot-last.txt", "10000000,1,1,1,10,10,1,-1,-1,-1\n")).size(), 1u);
}

// A MOT box whose finite x and w add up to infinity (1e308 + 1e308) was returned with x2 = inf
// (postcondition "detection box finite" / "row box finite"); the tracker would then compute NaN
// costs. Now it is an error at its row and column: the corner x + w is a coordinate, within the
// box rule's ±1e9 (cort/geometry/box_check.hpp), as x and y themselves are.
TEST(FuzzFindings, MotBoxWhoseCornerOverflowsIsAnError) {
  const io::testing::TempDir dir;
  const std::string wide = dir.write("wide.txt", "1,-1,1,1,10,10,1\n1,-1,1e9,0,1.7976931348623157e308,10,1\n");
  EXPECT_TRUE(io::testing::throwsParseError([&] { io::readMotDetections(wide, 0); }, wide, 2,
                                            "column 5 (w): x + w is 1.79769e+308, outside [-1e+09, 1e+09]"));
  EXPECT_TRUE(io::testing::throwsParseError([&] { io::readMotTracks(wide); }, wide, 2,
                                            "column 5 (w): x + w is 1.79769e+308, outside [-1e+09, 1e+09]"));
  const std::string tall = dir.write("tall.txt", "1,-1,0,1e9,10,1e308,1\n");
  EXPECT_TRUE(io::testing::throwsParseError([&] { io::readMotDetections(tall, 0); }, tall, 1,
                                            "column 6 (h): y + h is 1e+308, outside [-1e+09, 1e+09]"));
  const std::string corner = dir.write("corner.txt", "1,-1,1e308,0,1e308,10,1\n");
  EXPECT_TRUE(io::testing::throwsParseError([&] { io::readMotDetections(corner, 0); }, corner, 1,
                                            "column 3 (x): '1e308' is outside [-1e+09, 1e+09] (box coordinates)"));
  EXPECT_EQ(io::readMotDetections(dir.write("big.txt", "1,-1,-1e9,0,2e9,10,1\n"), 0).frames.size(), 1u);
}

}  // namespace
}  // namespace cort
