// The configuration on cort/tracker_config (cort/dds/tracker_configuration.hpp), without DDS
// traffic: what the tracker publishes reads back to the same fingerprint, the execution keys are
// not part of it, a message whose YAML does not give its fingerprint is refused, the first
// differing key is named; and the recorder's way of writing rows (Track.reported, the published
// class table).

#include "cort/dds/tracker_configuration.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cort/app/reported_track_count.hpp"
#include "cort/app/result_writer.hpp"
#include "cort/config/presets.hpp"
#include "integration/run_command.hpp"

namespace {

using cort::config::CortConfig;

CortConfig preset(const std::string& name, const std::vector<std::string>& overrides = {}) {
  CortConfig c = cort::config::parseConfig(*cort::config::presetYaml(name), "preset " + name, overrides);
  cort::applyMode(c.tracker, c.mode);
  return c;
}

TEST(TrackerConfiguration, ThePublishedMessageReadsBackToItsFingerprint) {
  const CortConfig c = preset("synthetic", {"output.dead_reckoned=true", "groups=Car+Pedestrian,Cyclist"});
  const CortConfig published = cort::dds::pipelineConfig(c.tracker, c.mode);
  const auto m = cort::dds::toConfigurationMessage(published, "host:42");
  EXPECT_EQ(m.tracker(), "host:42");
  EXPECT_EQ(m.fingerprint(), cort::config::configFingerprint(published));
  EXPECT_EQ(m.yaml(), cort::config::toYaml(published));
  EXPECT_EQ(m.class_names(), (std::vector<std::string>{"Car", "Pedestrian", "Cyclist"}));
  EXPECT_EQ(m.groups(), (std::vector<std::string>{"Car+Pedestrian", "Cyclist"}));
  EXPECT_FALSE(m.output_tentative());
  EXPECT_TRUE(m.output_dead_reckoned());

  const cort::dds::AdoptedConfiguration a = cort::dds::fromConfigurationMessage(m);
  EXPECT_EQ(a.fingerprint, m.fingerprint());
  EXPECT_EQ(a.tracker_id, "host:42");
  EXPECT_EQ(cort::dds::pipelineFingerprint(a.tracker, a.config.mode), m.fingerprint());
  EXPECT_TRUE(a.tracker.output.dead_reckoned);
}

TEST(TrackerConfiguration, ThreadsAndParallelMinPairsAreNotPartOfIt) {
  CortConfig c = preset("synthetic");
  const std::uint64_t base = cort::dds::pipelineFingerprint(c.tracker, c.mode);
  c.tracker.threads = 8;
  c.tracker.parallel_min_pairs = 0;
  EXPECT_EQ(cort::dds::pipelineFingerprint(c.tracker, c.mode), base);
  c.tracker.stage1.max_cost = 0.5;
  EXPECT_NE(cort::dds::pipelineFingerprint(c.tracker, c.mode), base);
  // The mode is: monolithic applied is another configuration.
  CortConfig m = preset("synthetic");
  cort::applyMode(m.tracker, cort::TrackerMode::Monolithic);
  EXPECT_NE(cort::dds::pipelineFingerprint(m.tracker, cort::TrackerMode::Monolithic), base);
}

TEST(TrackerConfiguration, AMessageWhoseYamlIsNotItsFingerprintIsRefused) {
  const CortConfig c = preset("kitti");
  auto m = cort::dds::toConfigurationMessage(cort::dds::pipelineConfig(c.tracker, c.mode), "host:7");
  m.fingerprint(m.fingerprint() ^ 1);
  try {
    cort::dds::fromConfigurationMessage(m);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cort/tracker_config of tracker 'host:7'"), std::string::npos) << what;
    EXPECT_NE(what.find("fingerprint"), std::string::npos) << what;
  }
  auto bad = cort::dds::toConfigurationMessage(cort::dds::pipelineConfig(c.tracker, c.mode), "host:7");
  bad.yaml("classes: [");
  EXPECT_THROW(cort::dds::fromConfigurationMessage(bad), std::invalid_argument);
}

TEST(TrackerConfiguration, FirstDifferenceNamesTheKey) {
  const auto yaml = [](const std::vector<std::string>& overrides) {
    const CortConfig c = preset("synthetic", overrides);
    return cort::config::toYaml(cort::dds::pipelineConfig(c.tracker, c.mode));
  };
  const std::string base = yaml({});
  EXPECT_TRUE(cort::dds::firstDifference(base, base).key.empty());
  const auto d = cort::dds::firstDifference(base, yaml({"stage1.max_cost=0.5"}));
  EXPECT_EQ(d.key, "stage1.max_cost");
  EXPECT_EQ(d.first, "0.7");
  EXPECT_EQ(d.second, "0.5");
  EXPECT_EQ(d.describe("tracker", "solver"), "stage1.max_cost: 0.7 (tracker) vs 0.5 (solver)");
  EXPECT_EQ(cort::dds::firstDifference(base, yaml({"output.tentative=true"})).key, "output.tentative");
  // A group's own parameter: the nested path, the side without it "(a section)" or absent.
  const auto g = cort::dds::firstDifference(yaml({"groups.Pedestrian.stage1.max_cost=0.9"}),
                                            yaml({"groups.Pedestrian.stage1.max_cost=0.8"}));
  EXPECT_EQ(g.key, "groups.Pedestrian.stage1.max_cost");
  EXPECT_EQ(g.describe("a", "b"), "groups.Pedestrian.stage1.max_cost: 0.9 (a) vs 0.8 (b)");
  EXPECT_EQ(cort::dds::firstDifference(base, yaml({"groups.Pedestrian.stage1.max_cost=0.9"})).key, "groups");
}

cort::TrackReport report(std::uint64_t id, cort::TrackState state, cort::ClassId class_id) {
  cort::TrackReport r;
  r.id = id;
  r.state = state;
  r.class_id = class_id;
  r.box = cort::Box::fromXywh(10, 20, 30, 40);
  return r;
}

// cort-record's rows: exactly the tracks marked reported (never a deleted one), named with the
// class table given, counted by distinct id.
TEST(TrackerConfiguration, RowsFollowTheReportedFlagsAndTheGivenClassTable) {
  const auto dir = cort::testing::scratchDir("tracker-configuration-rows");
  cort::app::ResultWriter writer(dir, cort::app::ResultFormat::Kitti, cort::ClassNames(), cort::OutputParams());
  const cort::ClassNames classes({"Car", "Pedestrian"});
  const std::vector<cort::TrackReport> tracks = {report(1, cort::TrackState::Tentative, 1),
                                                 report(2, cort::TrackState::Effective, 0),
                                                 report(3, cort::TrackState::Deleted, 0)};
  EXPECT_NO_THROW(writer.check(tracks, {true, true, true}, classes));
  EXPECT_THROW(writer.check({report(4, cort::TrackState::Effective, 2)}, {true}, classes), std::invalid_argument);
  EXPECT_NO_THROW(writer.check({report(4, cort::TrackState::Effective, 2)}, {false}, classes)) << "not a row";
  cort::app::ResultFile& file = writer.file("cam0");
  file.writeFrame(0, tracks, {true, false, true}, classes);  // a deleted track is never a row
  file.writeFrame(1, {report(1, cort::TrackState::Effective, 1)}, {true}, classes);
  writer.close();
  EXPECT_EQ(file.rows(), 2u);
  EXPECT_EQ(file.tracks(), 1u);
  const std::string text = cort::testing::readFile(file.path());
  EXPECT_EQ(text.rfind("0 1 Pedestrian ", 0), 0u) << text;
  EXPECT_NE(text.find("\n1 1 Pedestrian "), std::string::npos) << text;

  cort::app::ReportedTrackCount count;
  count.add(tracks, std::vector<bool>{false, true, true});
  EXPECT_EQ(count.count(), 1u);
  EXPECT_EQ(count.live(), 1u);
}

}  // namespace
