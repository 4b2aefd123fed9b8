// The tracker owns the configuration and the pipeline carries it (cort/tracker_config,
// services/dds/include/cort/dds/tracker_configuration.hpp):
//  - cort-record, given no configuration, writes cort-track's file for the tracker's output
//    policy (--set output.dead_reckoned=true, output.tentative=true), also when it starts after
//    the tracker published its configuration;
//  - a cort-solver run with another configuration is refused on both sides: the tracker solves
//    the group itself (result still cort-track's), the solver names the first differing key and
//    solves nothing; GroupFrames of another configuration are refused by the solver;
//  - a cort-solver given no configuration adopts the tracker's and serves it, with no failover;
//    without a tracker it gives up after --wait-config;
//  - tracks that arrive before their configuration wait for it; frames whose configuration never
//    comes are counted, not silently dropped, and at most 1024 wait at once.
// Figures come from the processes' --stats JSON; the refusals are also checked as the error lines
// they are. Start-up order comes from the processes' own waits, never from sleeps.
//
// Domains 180-185, 188, 200.

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/group_state.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = cort::testing::ChildProcess;

std::string sampleArgs() { return sceneArgs(sample()); }

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

// cort-track's file for the sample with `set` (" --set KEY=VALUE ...").
std::string cortTrack(const fs::path& dir, const std::string& name, const std::string& set) {
  const fs::path out = dir / (name + ".txt");
  const auto r = runCommand(std::string(CORT_TRACK_BIN) + " " + sampleArgs() + set + " -q -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return readFile(out);
}

// The case: cort-tracker -c synthetic --set output.dead_reckoned=true recorded by a
// cort-record that has no configuration gave 1504 rows (the recorder applied its own default
// policy); cort-track gives 1862. Now the recorder follows Track.reported and names classes from
// cort/tracker_config: cort-track's file byte for byte. With output.tentative the recorder starts
// only after the tracker has published its configuration (TRANSIENT_LOCAL brings it).
TEST(PipelineConfig, RecordFollowsTheTrackersOutputPolicyWithoutAConfiguration) {
  const fs::path dir = scratchDir("pipeline-config-policy");
  const std::string frames = std::to_string(kSampleFrames);
  const std::string default_rows = cortTrack(dir, "default", "");
  struct Case {
    int domain;
    std::string set;
    bool recorder_late;
  };
  for (const Case& c : {Case{180, " --set output.dead_reckoned=true", false}, Case{181, " --set output.tentative=true", true}}) {
    SCOPED_TRACE(c.set);
    const std::string n = std::to_string(c.domain);
    const std::string expected = cortTrack(dir, "track" + n, c.set);
    ASSERT_GT(lines(expected), lines(default_rows)) << "the policy adds rows";
    if (c.set.find("dead_reckoned") != std::string::npos) {
      EXPECT_EQ(lines(expected), 1862u);
    }

    const fs::path out = dir / ("out" + n);
    const std::string record_cmd = std::string(CORT_RECORD_BIN) + " -o " + out.string() + " --expect-frames " + frames +
                                   domainArg(c.domain) + statsArg(dir / ("record" + n + ".json"));
    std::unique_ptr<Child> record;
    if (!c.recorder_late) record = std::make_unique<Child>(record_cmd, dir / ("record" + n + ".log"));
    Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic" + c.set +
                      " --embeddings --join-wait-ms 2000 --wait-subscribers 1 --wait-timeout 30 --frames " + frames +
                      domainArg(c.domain) + statsArg(dir / ("tracker" + n + ".json")),
                  dir / ("tracker" + n + ".log"));
    if (c.recorder_late) {
      // The start-up line comes after the constructor published the configuration.
      ASSERT_TRUE(waitForLog(tracker, "on cort/tracker_config")) << tracker.log();
      record = std::make_unique<Child>(record_cmd, dir / ("record" + n + ".log"));
    }
    const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + sampleArgs() + " -q --max-speed --wait-timeout 30" +
                                   domainArg(c.domain));
    ASSERT_EQ(replay.exit_code, 0) << replay.output;
    EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
    EXPECT_EQ(record->wait(60s), 0) << record->log();
    EXPECT_EQ(readFile(out / "synthetic.txt"), expected) << record->log() << tracker.log();
    const auto recorded = readStats(dir / ("record" + n + ".json"));
    EXPECT_EQ(count(recorded, "frames"), static_cast<std::uint64_t>(kSampleFrames));
    EXPECT_EQ(count(recorded, "configurations"), 1u);
    EXPECT_EQ(count(recorded, "unconfigured"), 0u);
    EXPECT_EQ(recorded["streams"]["synthetic"]["rows"], lines(expected));
  }
}

// Tracks that arrive before their configuration wait for it and are then written as cort-track
// writes them; frames whose configuration never comes are not written but counted (unconfigured),
// except the first ones, which have no row (they need no class name); behind a waiting frame its
// stream's later frames wait too, so frames stay in order. Tracks published here by an in-process
// Tracker: the stream without a configuration first, then the other, then its configuration.
TEST(PipelineConfig, RecordWaitsForALateConfigurationAndCountsFramesWithoutOne) {
  constexpr int kDomain = 188;
  const fs::path dir = scratchDir("pipeline-config-late");
  const auto seq = makeScene(dir / "scene", 80, 5);
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + sceneArgs(dir / "scene") + " -q -o " +
                                (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const auto config = syntheticTrackerConfig();
  const auto published = cort::dds::pipelineConfig(config.tracker, config.mode);
  const std::uint64_t fingerprint = cort::config::configFingerprint(published);

  cort::Tracker tracker(config.tracker);
  std::vector<cort::msg::TrackFrame> frames;
  for (const cort::Frame& frame : seq.frames)
    frames.push_back(cort::dds::toTracksMessage(tracker.step(frame), "late", 0, false, config.tracker.output));
  // The same frames again on a stream whose configuration never comes; the first frames have no
  // row yet (tracks are tentative).
  std::vector<cort::msg::TrackFrame> orphans = frames;
  std::size_t first_row = orphans.size();
  for (std::size_t i = 0; i < orphans.size(); ++i) {
    orphans[i].stream("orphan");
    orphans[i].config_fingerprint(0xdead);
    const auto& t = orphans[i].tracks();
    if (first_row == orphans.size() && std::any_of(t.begin(), t.end(), [](const auto& k) { return k.reported(); }))
      first_row = i;
  }
  for (auto& m : frames) m.config_fingerprint(fingerprint);
  ASSERT_GT(first_row, 0u);
  ASSERT_LT(first_row, orphans.size());
  // The recorder stops once every frame it can write is written: the last is the other stream's
  // last, which arrives after every orphan frame.
  const std::size_t expect = frames.size() + first_row;

  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + " --expect-frames " +
                   std::to_string(expect) + domainArg(kDomain) + statsArg(dir / "record.json"),
               dir / "record.log");
  {
    cort::dds::Participant participant("pipeline_config_test", kDomain);
    cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(participant, cort::dds::topic::kTracks,
                                                                                cort::dds::tracksQos());
    ASSERT_TRUE(writer.waitForReaders(1, 20s)) << record.log();
    for (const auto& m : orphans) ASSERT_TRUE(writer.write(m));
    for (const auto& m : frames) ASSERT_TRUE(writer.write(m));
    ASSERT_TRUE(writer.waitForAcknowledgments(20s));
    cort::dds::Writer<cort::msg::TrackerConfiguration, cort::msg::TrackerConfigurationPubSubType> configuration(
        participant, cort::dds::topic::kTrackerConfig, cort::dds::trackerConfigQos());
    ASSERT_TRUE(configuration.write(cort::dds::toConfigurationMessage(published, "pipeline_config_test")));
    ASSERT_EQ(record.wait(30s), 0) << record.log();
  }
  EXPECT_EQ(readFile(dir / "out" / "late.txt"), readFile(dir / "track.txt")) << record.log();
  const auto stats = readStats(dir / "record.json");
  EXPECT_EQ(count(stats, "unconfigured"), orphans.size() - first_row);
  EXPECT_EQ(count(stats, "configurations"), 1u);
  EXPECT_EQ(stats["streams"]["orphan"]["frames"], first_row);
  EXPECT_EQ(stats["streams"]["orphan"]["rows"], 0);
  EXPECT_NE(record.log().find("no cort/tracker_config with fingerprint 000000000000dead"), std::string::npos)
      << record.log();
}

// The waiting is bounded: frames of 14 streams whose configuration never comes, more than
// kMaxUnconfigured (1024) in all. Beyond the bound the oldest is given up at once (the warning
// says the bound was reached) and every one is counted; the frames without a row are written.
TEST(PipelineConfig, RecordWaitsForAtMost1024FramesWithoutAConfiguration) {
  constexpr int kDomain = 200;
  constexpr std::size_t kStreams = 14;
  const fs::path dir = scratchDir("pipeline-config-bound");
  const auto seq = makeScene(dir / "scene", 80, 5);
  const auto config = syntheticTrackerConfig();
  cort::Tracker tracker(config.tracker);
  std::vector<cort::msg::TrackFrame> frames;
  std::size_t first_row = seq.frames.size();
  for (const cort::Frame& frame : seq.frames) {
    frames.push_back(cort::dds::toTracksMessage(tracker.step(frame), "orphan", 0, false, config.tracker.output));
    frames.back().config_fingerprint(0xdead);
    const auto& t = frames.back().tracks();
    if (first_row == seq.frames.size() && std::any_of(t.begin(), t.end(), [](const auto& k) { return k.reported(); }))
      first_row = frames.size() - 1;
  }
  const std::size_t waiting = kStreams * (frames.size() - first_row);
  ASSERT_GT(waiting, 1024u);

  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + domainArg(kDomain) +
                   statsArg(dir / "record.json"),
               dir / "record.log");
  {
    cort::dds::Participant participant("pipeline_config_test", kDomain);
    cort::dds::Writer<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> writer(participant, cort::dds::topic::kTracks,
                                                                                cort::dds::tracksQos());
    ASSERT_TRUE(writer.waitForReaders(1, 20s)) << record.log();
    for (std::size_t s = 0; s < kStreams; ++s)
      for (auto m : frames) {
        m.stream("orphan-" + std::to_string(s));
        ASSERT_TRUE(writer.write(m));
      }
    ASSERT_TRUE(writer.waitForAcknowledgments(20s));
  }
  record.signal(SIGINT);
  ASSERT_EQ(record.wait(20s), 0) << record.log();
  const auto stats = readStats(dir / "record.json");
  EXPECT_EQ(count(stats, "unconfigured"), waiting) << stats.dump(1);
  EXPECT_EQ(count(stats, "frames"), kStreams * first_row);
  EXPECT_EQ(count(stats, "messages"), kStreams * frames.size());
  EXPECT_NE(record.log().find("(1024 frames waited for theirs)"), std::string::npos) << record.log();
}

// cort-solver --set stage1.max_cost=0.5 for the Car group: the tracker sees another fingerprint on
// cort/solver_status, says so once (solver id, both fingerprints, the fix), never sends it a frame
// it would use, and solves Car itself: still cort-track's file byte for byte. The solver names
// the first differing key and solves nothing.
TEST(PipelineConfig, ASolverWithAnotherConfigurationIsRefused) {
  constexpr int kDomain = 182;
  const fs::path dir = scratchDir("pipeline-config-refused");
  const std::string expected = cortTrack(dir, "track", "");
  const std::string frames = std::to_string(kSampleFrames);
  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic --set stage1.max_cost=0.5" + domainArg(kDomain) +
                statsArg(dir / "car.json"),
            dir / "car.log");
  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + " --expect-frames " + frames +
                   domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --embeddings --join-wait-ms 2000 --remote-groups Car"
                    " --solver-timeout-ms 5000 --wait-solvers 20 --wait-subscribers 1 --wait-timeout 30 --frames " +
                    frames + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay =
      runCommand(std::string(CORT_REPLAY_BIN) + " " + sampleArgs() + " -q --max-speed --wait-timeout 30" + domainArg(kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  car.signal(SIGINT);
  EXPECT_EQ(car.wait(10s), 0) << car.log();

  EXPECT_EQ(readFile(dir / "out" / "synthetic.txt"), expected) << tracker.log();
  const auto tracked = readStats(dir / "tracker.json");
  const auto solver = readStats(dir / "car.json");
  const std::string ours = tracked["config_fingerprint"], theirs = solver["config_fingerprint"];
  ASSERT_EQ(ours.size(), 16u);
  ASSERT_NE(ours, theirs);
  EXPECT_EQ(count(tracked, "frames"), static_cast<std::uint64_t>(kSampleFrames));
  EXPECT_EQ(count(tracked, "remote_frames"), 0u) << tracker.log();
  EXPECT_LE(count(tracked, "failovers"), 1u) << "at most the first frame, if the group started remote";
  const std::string log = tracker.log();
  const std::string refusal = "cort-solver " + solver["solver_id"].get<std::string>() + " (group Car) runs configuration " +
                              theirs + ", not this tracker's configuration " + ours;
  EXPECT_NE(log.find(refusal), std::string::npos) << log;
  EXPECT_NE(log.find("start cort-solver without -c"), std::string::npos) << log;
  EXPECT_EQ(log.find(refusal, log.find(refusal) + 1), std::string::npos) << "reported once\n" << log;

  EXPECT_EQ(solver["config_source"], "own");
  EXPECT_EQ(count(solver, "solved"), 0u) << car.log();
  EXPECT_EQ(count(solver, "refused_configurations"), 1u) << car.log();
  EXPECT_NE(car.log().find("runs configuration " + ours + ", this solver " + theirs +
                           " (first difference: stage1.max_cost: 0.7 (tracker) vs 0.5 (solver))"),
            std::string::npos)
      << car.log();
}

// GroupFrames that carry another configuration's fingerprint (published here, as a tracker with
// another configuration would) are refused by a solver: counted, one line, none solved. A last
// frame with the solver's own fingerprint is answered, so every earlier one has been handled.
// A cort-solver's peer playing the tracker: the group's frames writer and answers reader.
struct TrackerSide {
  TrackerSide(int domain, const std::string& group)
      : participant("pipeline_config_test", domain),
        frames(participant, cort::dds::topic::groupFrames(group), cort::dds::groupQos()),
        answers(participant, cort::dds::topic::groupTracks(group), cort::dds::groupQos()) {}
  cort::dds::Participant participant;
  cort::dds::Writer<cort::msg::GroupFrame, cort::msg::GroupFramePubSubType> frames;
  cort::dds::Reader<cort::msg::GroupTracks, cort::msg::GroupTracksPubSubType> answers;
};

TEST(PipelineConfig, ASolverRefusesGroupFramesOfAnotherConfiguration) {
  constexpr int kDomain = 183;
  constexpr int kFrames = 20;
  const fs::path dir = scratchDir("pipeline-config-group-frames");
  const auto synthetic = syntheticTrackerConfig();
  const std::uint64_t fingerprint = cort::dds::pipelineFingerprint(synthetic.tracker, synthetic.mode);
  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain) + statsArg(dir / "car.json"),
            dir / "car.log");
  {
    TrackerSide tracker(kDomain, "Car");
    auto& frames = tracker.frames;
    auto& answers = tracker.answers;
    ASSERT_TRUE(frames.waitForReaders(1, 20s)) << car.log();
    ASSERT_TRUE(answers.waitForWriters(1, 20s)) << car.log();
    for (int f = 0; f <= kFrames; ++f) {
      cort::msg::GroupFrame m;
      m.stream("cam0");
      m.group("Car");
      m.frames().emplace_back().frame(f);
      m.config_fingerprint(f < kFrames ? 0x1234 : fingerprint);
      ASSERT_TRUE(frames.write(m));
    }
    const auto answer = answers.take(20s);
    ASSERT_TRUE(answer) << car.log();
    ASSERT_EQ(answer->frames().size(), 1u);
    EXPECT_EQ(answer->frames()[0].frame(), kFrames) << "only the frame of the solver's configuration is answered";
  }
  car.signal(SIGINT);
  ASSERT_EQ(car.wait(10s), 0) << car.log();
  const auto solver = readStats(dir / "car.json");
  EXPECT_EQ(solver["config_fingerprint"], cort::config::formatFingerprint(fingerprint));
  EXPECT_EQ(count(solver, "refused_frames"), static_cast<std::uint64_t>(kFrames)) << car.log();
  EXPECT_EQ(count(solver, "solved"), 1u);
  const std::string log = car.log();
  const std::string line = "made with configuration 0000000000001234, this solver runs " +
                           cort::config::formatFingerprint(fingerprint) + "; refused";
  EXPECT_NE(log.find(line), std::string::npos) << log;
  EXPECT_EQ(log.find(line, log.find(line) + 1), std::string::npos) << "one line per fingerprint\n" << log;
}

// GroupFrame batches from a hostile or broken tracker: too long (kMaxBatchFrames + 1 frames),
// frames out of order, one bad frame in an otherwise valid batch, more detections in all than a
// frame may hold. cort-solver refuses each as a whole without crashing (counted as
// refused_batches, their frames as invalid, one rate-limited line), and still answers the valid
// batch that follows with one GroupTracks sample holding an answer per frame, in order. The
// same for hand-back states (GroupFrame.resume) that are malformed or do not suit the group; a
// valid one is restored, and its tracks go on under their ids.
TEST(PipelineConfig, ASolverRefusesInvalidGroupFrameBatches) {
  constexpr int kDomain = 209;
  const fs::path dir = scratchDir("pipeline-config-hostile-batches");
  const auto synthetic = syntheticTrackerConfig();
  const std::uint64_t fingerprint = cort::dds::pipelineFingerprint(synthetic.tracker, synthetic.mode);
  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + domainArg(kDomain) + statsArg(dir / "car.json"),
            dir / "car.log");
  const auto batch = [&](const std::vector<std::int64_t>& frames, std::size_t detections) {
    cort::msg::GroupFrame m;
    m.stream("cam0");
    m.group("Car");
    m.config_fingerprint(fingerprint);
    for (std::int64_t f : frames) {
      cort::msg::GroupFrameEntry& entry = m.frames().emplace_back();
      entry.frame(f);
      for (std::size_t d = 0; d < detections; ++d) {
        cort::msg::Detection det;
        det.class_id(0);
        det.score(0.9f);
        const double x = 10.0 + 40.0 * static_cast<double>(d);
        det.box().x1(x);
        det.box().y1(10.0);
        det.box().x2(x + 30.0);
        det.box().y2(60.0);
        entry.detections().push_back(det);
        entry.detection_index().push_back(static_cast<std::int32_t>(d));
      }
    }
    return m;
  };
  std::vector<std::int64_t> too_long(cort::dds::kMaxBatchFrames + 1);
  for (std::size_t i = 0; i < too_long.size(); ++i) too_long[i] = static_cast<std::int64_t>(i);
  {
    TrackerSide tracker(kDomain, "Car");
    auto& frames = tracker.frames;
    auto& answers = tracker.answers;
    ASSERT_TRUE(frames.waitForReaders(1, 20s)) << car.log();
    ASSERT_TRUE(answers.waitForWriters(1, 20s)) << car.log();
    ASSERT_TRUE(frames.write(batch(too_long, 1)));
    ASSERT_TRUE(frames.write(batch({3, 2}, 1)));
    auto bad_frame = batch({0, 1, 2}, 2);
    bad_frame.frames()[1].detections()[1].score(std::numeric_limits<float>::quiet_NaN());
    ASSERT_TRUE(frames.write(bad_frame));
    auto crowded = batch({0, 1}, 0);  // each frame within the limit, the two together above it
    for (cort::msg::GroupFrameEntry& entry : crowded.frames()) {
      entry.detections().resize(cort::dds::kMaxDetections / 2 + 1);
      entry.detection_index().resize(entry.detections().size());
      for (std::size_t d = 0; d < entry.detection_index().size(); ++d)
        entry.detection_index()[d] = static_cast<std::int32_t>(d);
    }
    ASSERT_TRUE(frames.write(crowded));
    ASSERT_TRUE(frames.write(batch({0, 1, 2, 3, 4}, 2)));
    const auto answer = answers.take(20s);
    ASSERT_TRUE(answer) << car.log();
    ASSERT_EQ(answer->frames().size(), 5u) << "one sample answers the valid batch";
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_EQ(answer->frames()[i].frame(), static_cast<std::int64_t>(i));
      EXPECT_EQ(answer->frames()[i].tracks().size(), 2u) << "frame " << i;
    }
    // Hand-backs (GroupFrame.resume): the tracker's state of the group after frame 9, made by a
    // ClassSolver of the solver's configuration, its ids moved to 41 and 42. Malformed (NaN): the
    // batch is refused by validation; not suiting the group (a class vote for a one-class
    // group): refused by restore (refused_resumes); valid: the batch is solved from it.
    cort::TrackerConfig car_config = synthetic.tracker;
    cort::applyMode(car_config, synthetic.mode);
    const cort::ClassNames classes(car_config.classes);
    const cort::ClassGroup car_group =
        cort::findClassGroup(cort::makeClassGroups(car_config, classes), classes, "Car");
    cort::ClassSolver handed(car_group, cort::groupConfig(car_config, car_group));
    for (std::int64_t f = 0; f < 10; ++f) {
      cort::Frame frame = cort::dds::toGroupFrame(batch({f}, 2).frames().front());
      handed.step(frame, {0, 1});
    }
    cort::GroupSnapshot state = handed.snapshot();
    ASSERT_EQ(state.tracks.size(), 2u);
    for (cort::TrackSnapshot& t : state.tracks) t.local_id += 40;
    state.next_local_id += 40;
    const auto resumed = [&](const std::function<void(cort::msg::GroupState&)>& change) {
      cort::msg::GroupFrame m = batch({10, 11}, 2);
      m.resume().push_back(cort::dds::toGroupStateMessage(state, "cam0", 0, "Car", fingerprint));
      change(m.resume().front());
      return m;
    };
    ASSERT_TRUE(frames.write(resumed([](cort::msg::GroupState& m) { m.tracks()[0].kalman_state()[0] = std::nan(""); })));
    ASSERT_TRUE(frames.write(resumed([](cort::msg::GroupState& m) { m.tracks()[1].votes({0.5, 0.5}); })));
    ASSERT_TRUE(frames.write(resumed([](cort::msg::GroupState&) {})));
    const auto goes_on = answers.take(20s);
    ASSERT_TRUE(goes_on) << car.log();
    ASSERT_EQ(goes_on->frames().size(), 2u);
    for (const cort::msg::GroupTracksEntry& e : goes_on->frames()) {
      ASSERT_EQ(e.tracks().size(), 2u) << "frame " << e.frame();
      EXPECT_EQ(e.tracks()[0].id(), 41u) << "the handed-back tracks go on under their ids";
      EXPECT_EQ(e.tracks()[1].id(), 42u);
      EXPECT_EQ(e.tracks()[0].hits(), static_cast<std::uint32_t>(e.frame() + 1)) << "and their counts";
    }
    EXPECT_FALSE(answers.take(200ms)) << "nothing answers the refused batches";
  }
  car.signal(SIGINT);
  ASSERT_EQ(car.wait(10s), 0) << car.log();
  const auto solver = readStats(dir / "car.json");
  EXPECT_EQ(count(solver, "refused_batches"), 6u) << car.log();
  EXPECT_EQ(count(solver, "invalid"), too_long.size() + 2 + 3 + 2 + 2 + 2) << car.log();
  EXPECT_EQ(count(solver, "solved"), 7u) << car.log();
  EXPECT_EQ(count(solver, "refused_resumes"), 1u) << car.log();
  EXPECT_EQ(count(solver, "resumed"), 1u) << car.log();
  const std::string log = car.log();
  EXPECT_NE(log.find("cort/group/Car/frames frame 0: frames has 65 elements, more than the limit of 64"),
            std::string::npos)
      << log;
}

// cort-solvers given no configuration adopt the tracker's from cort/tracker_config (here with an
// output policy and a thread count of the tracker's own, neither of which a solver is told) and
// serve it: cort-track's file, every frame answered remotely, no failover.
TEST(PipelineConfig, ASolverWithoutAConfigurationAdoptsTheTrackers) {
  constexpr int kDomain = 184;
  const fs::path dir = scratchDir("pipeline-config-adopt");
  const std::string set = " --set output.dead_reckoned=true --set stage1.max_cost=0.6";
  const std::string expected = cortTrack(dir, "track", set);
  const std::string frames = std::to_string(kSampleFrames);
  Child car(std::string(CORT_SOLVER_BIN) + " --group Car" + domainArg(kDomain) + statsArg(dir / "car.json"),
            dir / "car.log");
  Child pedestrian(std::string(CORT_SOLVER_BIN) + " --group Pedestrian" + domainArg(kDomain) +
                       statsArg(dir / "pedestrian.json"),
                   dir / "pedestrian.log");
  // They say they wait before any tracker exists.
  ASSERT_TRUE(waitForLog(car, "waiting for a cort-tracker's configuration")) << car.log();
  Child record(std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + " --expect-frames " + frames +
                   domainArg(kDomain),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic" + set +
                    " --threads 2 --embeddings --join-wait-ms 2000 --remote-groups Car,Pedestrian"
                    " --solver-timeout-ms 5000 --wait-solvers 20 --wait-subscribers 1 --wait-timeout 30 --frames " +
                    frames + domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay =
      runCommand(std::string(CORT_REPLAY_BIN) + " " + sampleArgs() + " -q --max-speed --wait-timeout 30" + domainArg(kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  car.signal(SIGINT);
  pedestrian.signal(SIGINT);
  EXPECT_EQ(car.wait(10s), 0) << car.log();
  EXPECT_EQ(pedestrian.wait(10s), 0) << pedestrian.log();

  EXPECT_EQ(readFile(dir / "out" / "synthetic.txt"), expected) << tracker.log() << car.log();
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "failovers"), 0u) << tracker.log();
  EXPECT_EQ(count(tracked, "remote_frames"), 2u * kSampleFrames) << tracker.log();
  for (const char* name : {"car", "pedestrian"}) {
    SCOPED_TRACE(name);
    const auto solver = readStats(dir / (std::string(name) + ".json"));
    EXPECT_EQ(solver["config_fingerprint"], tracked["config_fingerprint"]);
    EXPECT_EQ(solver["config_source"].get<std::string>().rfind("adopted from cort-tracker ", 0), 0u) << solver.dump();
    EXPECT_EQ(count(solver, "solved"), static_cast<std::uint64_t>(kSampleFrames));
    EXPECT_EQ(count(solver, "refused_frames"), 0u);
  }
  // The published configuration is the tracker's: what a solver parses has the same fingerprint.
  auto published = cort::config::parseConfig(*cort::config::presetYaml("synthetic"), "preset synthetic",
                                             {"output.dead_reckoned=true", "stage1.max_cost=0.6"});
  cort::applyMode(published.tracker, published.mode);
  EXPECT_EQ(tracked["config_fingerprint"],
            cort::config::formatFingerprint(cort::config::configFingerprint(
                cort::dds::pipelineConfig(published.tracker, published.mode))));
}

// Without a tracker, an adopting solver says what it waits for and gives up at --wait-config
// (exit 1, naming the topic); --print-config needs a configuration of its own (exit 2).
TEST(PipelineConfig, AnAdoptingSolverWaitsBoundedForATracker) {
  constexpr int kDomain = 185;
  const auto alone = runCommand(std::string(CORT_SOLVER_BIN) + " --group Car --wait-config 0.5" + domainArg(kDomain));
  EXPECT_EQ(alone.exit_code, 1) << alone.output;
  EXPECT_NE(alone.output.find("waiting for a cort-tracker's configuration on cort/tracker_config"), std::string::npos)
      << alone.output;
  EXPECT_NE(alone.output.find("no cort-tracker published its configuration on cort/tracker_config within 0.5 s"),
            std::string::npos)
      << alone.output;
  EXPECT_EQ(runCommand(std::string(CORT_SOLVER_BIN) + " --group Car --print-config").exit_code, 2);
  const auto printed = runCommand(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic --print-config");
  EXPECT_EQ(printed.exit_code, 0);
  EXPECT_NE(printed.output.find("classes: [Car, Pedestrian, Cyclist]"), std::string::npos) << printed.output;
}

}  // namespace
