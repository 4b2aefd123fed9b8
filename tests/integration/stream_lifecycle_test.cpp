// Streams as instances that expire (services/README.md, "Streams: limits and expiry"):
//  - 70 streams at once, more than the 64 an endpoint used to hold, through one cort-tracker and
//    cort-record, then the same 70 as a cort-replay of 70 sequences: every file equals
//    cort-track's;
//  - a publisher holding more names than --max-streams: the tracker refuses the streams beyond
//    (counted, logged by name) and serves the one it holds; once the names idle they expire
//    (their runs end: a TrackFrame with end_of_stream each) and a new stream is tracked;
//  - a publisher holding more names than the tracker's DDS instance table: the samples DDS drops
//    are counted (dds_rejected), and once that publisher unregisters them a new stream is tracked;
//  - a writer at its own stream limit says so: the stream and the limit;
//  - a cort-solver drops a stream idle for its --stream-timeout and refuses the rest of that run,
//    and the tracker fails over to its local solver.
// Figures come from each process's --stats JSON; nothing waits on a wall-clock threshold (the
// expiry is waited for through the TrackFrames it publishes).
//
// DDS domains 215, 216, 217, 222.

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"
#include "integration/tracker_session.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = ChildProcess;
using DetectionsWriter = cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;

std::string streamName(int s) {
  char name[16];
  std::snprintf(name, sizeof name, "%04d", s);
  return name;
}

cort::msg::DetectionFrame frameOf(const cort::Frame& f, const std::string& stream) {
  return cort::dds::toDetectionsMessage(f, {stream, 1, 1242, 375});
}

cort::msg::DetectionFrame endOf(const std::string& stream) {
  cort::msg::DetectionFrame end;
  end.stream(stream);
  end.stamp_ns(2);
  end.end_of_stream(true);
  return end;
}

// The TrackFrames of `stream` among `frames`, in order.
std::vector<cort::msg::TrackFrame> framesOf(const std::vector<cort::msg::TrackFrame>& frames, const std::string& stream) {
  std::vector<cort::msg::TrackFrame> out;
  for (const auto& f : frames)
    if (f.stream() == stream) out.push_back(f);
  return out;
}

// `got` (one run's TrackFrames, its end last) equals a fresh local Tracker on `frames` as
// published (without embeddings: the tracker runs IoU-only).
void expectFreshRun(const std::vector<cort::Frame>& frames, const std::vector<cort::msg::TrackFrame>& got) {
  ASSERT_EQ(got.size(), frames.size() + 1);
  cort::Tracker tracker(syntheticTrackerConfig().tracker);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    ASSERT_FALSE(got[k].end_of_stream());
    ASSERT_EQ(got[k].frame(), frames[k].number);
    expectSameTracks(tracker.step(cort::dds::toFrame(frameOf(frames[k], got[k].stream().to_string()))), got[k]);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_TRUE(got.back().end_of_stream());
}

TEST(StreamLimits, SeventyStreamsAtOnceThenSeventySequencesAreAllTrackedAndRecorded) {
  constexpr int kDomain = 215;
  constexpr int kStreams = 70, kFrames = 12;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("lifecycle-seventy");
  std::vector<cort::io::DetectionSequence> seqs;
  fs::create_directories(dir / "seqs");
  for (int s = 0; s < kStreams; ++s) {
    seqs.push_back(makeScene(dir / "scenes" / streamName(s), kFrames, 100 + s));
    fs::copy_file(dir / "scenes" / streamName(s) / "detections.txt", dir / "seqs" / (streamName(s) + ".txt"));
  }
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + (dir / "seqs").string() + " -c synthetic -q -o " +
                                (dir / "track").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + domainArg(kDomain) +
                   statsArg(dir / "record.json"),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --wait-subscribers 1 --wait-timeout 30 --idle-timeout 10" +
                    domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  {
    cort::dds::Participant participant("lifecycle-seventy", kDomain);
    DetectionsWriter writer(participant, cort::dds::topic::kDetections, cort::dds::detectionsQos().withMaxStreams(128));
    ASSERT_TRUE(writer.waitForReaders(1, 30s)) << tracker.log();
    // Interleaved: every stream is open from the first round to the last.
    for (int k = 0; k < kFrames; ++k)
      for (int s = 0; s < kStreams; ++s)
        ASSERT_TRUE(writer.write(frameOf(seqs[static_cast<std::size_t>(s)].frames[static_cast<std::size_t>(k)],
                                         streamName(s))))
            << "stream " << s << " frame " << k;
    for (int s = 0; s < kStreams; ++s) ASSERT_TRUE(writer.write(endOf(streamName(s))));
    ASSERT_TRUE(writer.waitForAcknowledgments(30s));
  }
  // The same sequences again, one after another: each stream's second run, OUT/<name>+2.txt.
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + (dir / "seqs").string() +
                                 " -c synthetic -q --max-speed --wait-timeout 30" + domainArg(kDomain) +
                                 statsArg(dir / "replay.json"));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  ASSERT_EQ(tracker.wait(60s), 0) << tracker.log();
  record.signal(SIGINT);
  ASSERT_EQ(record.wait(20s), 0) << record.log();
  for (int s = 0; s < kStreams; ++s) {
    SCOPED_TRACE(streamName(s));
    const std::string expected = readFile(dir / "track" / (streamName(s) + ".txt"));
    EXPECT_EQ(readFile(dir / "out" / (streamName(s) + ".txt")), expected);
    EXPECT_EQ(readFile(dir / "out" / (streamName(s) + "+2.txt")), expected);
  }
  EXPECT_EQ(count(readStats(dir / "replay.json"), "ends"), static_cast<std::uint64_t>(kStreams));
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "streams"), static_cast<std::uint64_t>(kStreams)) << tracker.log();
  EXPECT_EQ(count(tracked, "runs"), static_cast<std::uint64_t>(2 * kStreams));
  EXPECT_EQ(count(tracked, "streams_peak"), static_cast<std::uint64_t>(kStreams));
  EXPECT_EQ(count(tracked, "runs_ended_end_of_stream"), static_cast<std::uint64_t>(2 * kStreams));
  EXPECT_EQ(count(tracked, "frames"), static_cast<std::uint64_t>(2 * kStreams * kFrames));
  EXPECT_EQ(count(tracked, "refused_frames"), 0u);
  EXPECT_EQ(count(tracked, "dds_rejected"), 0u);
  const auto recorded = readStats(dir / "record.json");
  EXPECT_EQ(count(recorded, "closed_end_of_stream"), static_cast<std::uint64_t>(2 * kStreams)) << record.log();
  EXPECT_EQ(count(recorded, "frames"), static_cast<std::uint64_t>(2 * kStreams * kFrames));
}

// --max-streams 16 --stream-timeout 4. A good stream is held first; a hostile publisher then
// holds 40 names (one frame each, never ended, never unregistered): 15 are admitted, 25 refused.
// The good stream is served meanwhile; once the 15 have been idle 4 s their runs end, and a late
// stream is admitted and tracked.
TEST(StreamLimits, NamesHeldBeyondTheLimitAreRefusedAndExpireOnceIdle) {
  constexpr int kDomain = 216;
  constexpr int kHostile = 40, kLimit = 16;
  const ShmCleanup cleanup(kDomain);
  const auto good = syntheticScene(400, 81).detections.frames;
  const auto late = syntheticScene(30, 82).detections.frames;
  TrackerSession session("lifecycle-hostile", kDomain,
                         {"-c", "synthetic", "--max-streams", std::to_string(kLimit), "--stream-timeout", "4"}, false);
  // The hostile publisher is matched before the good stream starts, which then never pauses.
  cort::dds::Participant hostile_participant("lifecycle-hostile-publisher", kDomain);
  DetectionsWriter hostile(hostile_participant, cort::dds::topic::kDetections,
                           cort::dds::detectionsQos().withMaxStreams(kHostile));
  ASSERT_TRUE(session.ready()) << session.log();
  ASSERT_TRUE(hostile.waitForReaders(1, 30s));
  std::size_t sent = 0;
  for (; sent < 10; ++sent) ASSERT_TRUE(session.publish(frameOf(good[sent], "good")));
  ASSERT_TRUE(session.waitForTracks(sent, 30s)) << session.log();
  for (int s = 0; s < kHostile; ++s) ASSERT_TRUE(hostile.write(frameOf(good[0], "hostile" + std::to_string(s))));
  ASSERT_TRUE(hostile.waitForAcknowledgments(30s));
  // The good stream goes on at a camera's pace (20 Hz) until the admitted hostile names have
  // expired: one end_of_stream TrackFrame each.
  const auto hostileEnds = [&] {
    std::size_t n = 0;
    for (const auto& f : session.received()) n += f.end_of_stream() && f.stream().to_string().rfind("hostile", 0) == 0;
    return n;
  };
  while (hostileEnds() < static_cast<std::size_t>(kLimit - 1)) {
    ASSERT_LT(sent, good.size()) << "the hostile streams never expired\n" << session.log();
    ASSERT_TRUE(session.publish(frameOf(good[sent++], "good")));
    // Takes what comes for 50 ms: the camera's pace, not ordering anything.
    (void)session.waitForTracks(session.received().size() + 1000, 50ms);
  }
  for (const auto& f : late) ASSERT_TRUE(session.publish(frameOf(f, "late")));
  ASSERT_TRUE(session.endStream(endOf("late")));
  ASSERT_TRUE(session.endStream(endOf("good")));
  ASSERT_EQ(session.finish(), 0) << session.log();

  const std::vector<cort::Frame> good_sent(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(sent));
  expectFreshRun(good_sent, framesOf(session.received(), "good"));
  expectFreshRun(late, framesOf(session.received(), "late"));
  const auto& stats = session.stats();
  EXPECT_EQ(stats.value("refused_frames", 0), kHostile - (kLimit - 1)) << session.log();
  EXPECT_EQ(stats.value("refused_streams", 0), kHostile - (kLimit - 1));
  EXPECT_EQ(stats.value("runs_ended_idle", 0), kLimit - 1);
  EXPECT_EQ(stats.value("expired_streams", 0), kLimit - 1);
  EXPECT_EQ(stats.value("streams", 0), kLimit - 1 + 2);
  EXPECT_EQ(stats.value("streams_peak", 0), kLimit);
  EXPECT_EQ(stats.value("max_streams", 0), kLimit);
  EXPECT_EQ(stats.value("dds_rejected", -1), 0);
  // The refusals name the stream and the frame (the first ones: the log is rate-limited).
  EXPECT_NE(session.log().find("cort/detections stream 'hostile15' frame 0: refused, this tracker holds its limit of 16"),
            std::string::npos)
      << session.log();
}

// --max-streams 4: the tracker's DDS input reader holds 16 instances. A publisher holding 20
// names fills it: 4 streams are admitted, 12 refused by the tracker, and the 4 samples DDS
// dropped are counted. Once the publisher unregisters its names (as a well-behaved one does when
// it stops a stream), DDS frees them and a new stream is tracked.
TEST(StreamLimits, SamplesDdsDropsForAFullInstanceTableAreCountedUntilTheNamesAreUnregistered) {
  constexpr int kDomain = 217;
  constexpr int kNames = 20, kLimit = 4;
  const ShmCleanup cleanup(kDomain);
  const auto frames = syntheticScene(20, 83).detections.frames;
  TrackerSession session("lifecycle-dds-table", kDomain,
                         {"-c", "synthetic", "--max-streams", std::to_string(kLimit), "--stream-timeout", "0"}, false);
  ASSERT_TRUE(session.ready()) << session.log();
  {
    cort::dds::Participant participant("lifecycle-dds-table-publisher", kDomain);
    DetectionsWriter holder(participant, cort::dds::topic::kDetections, cort::dds::detectionsQos().withMaxStreams(kNames));
    ASSERT_TRUE(holder.waitForReaders(1, 30s));
    std::vector<cort::msg::DetectionFrame> held;
    for (int s = 0; s < kNames; ++s) {
      held.push_back(frameOf(frames[0], "held" + std::to_string(s)));
      ASSERT_TRUE(holder.write(held.back()));
    }
    ASSERT_TRUE(holder.waitForAcknowledgments(30s));
    ASSERT_TRUE(session.waitForTracks(kLimit, 30s)) << session.log();
    // The held streams end (so that the tracker has room) and the publisher unregisters them.
    for (int s = 0; s < kLimit; ++s) ASSERT_TRUE(holder.write(endOf("held" + std::to_string(s))));
    for (const auto& m : held) holder.unregisterWhenAcknowledged(m);
    ASSERT_TRUE(holder.waitForAcknowledgments(30s));
    holder.unregisterAcknowledged();
    ASSERT_TRUE(holder.waitForAcknowledgments(30s));
    ASSERT_TRUE(session.waitForTracks(2 * kLimit, 30s)) << session.log();
    for (const auto& f : frames) ASSERT_TRUE(session.publish(frameOf(f, "new")));
    ASSERT_TRUE(session.endStream(endOf("new")));
  }
  ASSERT_EQ(session.finish(), 0) << session.log();
  expectFreshRun(frames, framesOf(session.received(), "new"));
  const auto& stats = session.stats();
  EXPECT_EQ(stats.value("dds_rejected", 0), kNames - kLimit * cort::dds::kReaderInstancesPerStream) << session.log();
  EXPECT_EQ(stats.value("refused_frames", 0), kLimit * cort::dds::kReaderInstancesPerStream - kLimit);
  EXPECT_EQ(stats.value("runs_ended_end_of_stream", 0), kLimit + 1);
  EXPECT_NE(session.log().find("dropped by DDS before this tracker saw them"), std::string::npos) << session.log();
}

// A writer that holds its limit of streams (never unregistered: no reader here needs them gone)
// cannot register one more, and says which stream and which limit. cort-replay turns this into
// its error and exit status 1 (replay_node.cpp). A topic of its own: nothing else in the domain
// reads it.
TEST(StreamLimits, AWriterAtItsStreamLimitSaysSo) {
  cort::dds::Participant participant("lifecycle-writer-limit", 222);
  DetectionsWriter writer(participant, "cort/test/writer_limit", cort::dds::detectionsQos().withMaxStreams(2));
  const auto frame = syntheticScene(1, 84).detections.frames.front();
  ASSERT_TRUE(writer.write(frameOf(frame, "a")));
  ASSERT_TRUE(writer.write(frameOf(frame, "b")));
  ASSERT_TRUE(writer.write(frameOf(frame, "a"))) << "a stream it holds";
  const auto c = frameOf(frame, "c");
  ASSERT_FALSE(writer.write(c));
  EXPECT_EQ(writer.failureOf(c), DetectionsWriter::Failure::StreamLimit);
  EXPECT_EQ(writer.describeFailure(c, "c"),
            "cort/test/writer_limit: cannot register stream 'c': this writer holds its limit of 2 streams at once "
            "(--max-streams; ended streams are released once their readers acknowledge them)");
}

// A cort-solver whose stream stopped for --stream-timeout (its tracker kept the run: the
// tracker's own expiry is off here) drops the stream's solver. When the run goes on, the solver
// refuses its frames rather than solve them with a fresh solver that lacks the run's tracks, and
// the tracker fails over to its local solver: every frame is tracked, once.
TEST(StreamLimits, ASolverRefusesTheRestOfARunThatExpiredThere) {
  constexpr int kDomain = 222;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("lifecycle-solver");
  const auto frames = syntheticScene(40, 85).detections.frames;
  Child car(std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic --stream-timeout 1" + domainArg(kDomain) +
                statsArg(dir / "car.json"),
            dir / "car.log");
  TrackerSession session("lifecycle-solver-tracker", kDomain,
                         {"-c", "synthetic", "--remote-groups", "Car", "--wait-solvers", "30", "--solver-timeout-ms",
                          "1000", "--stream-timeout", "0"},
                         false);
  ASSERT_TRUE(session.ready()) << session.log();
  for (std::size_t k = 0; k < 20; ++k) ASSERT_TRUE(session.publish(frameOf(frames[k], "cam0")));
  ASSERT_TRUE(session.waitForTracks(20, 30s)) << session.log();
  ASSERT_TRUE(waitForLog(car, "stream 'cam0' run 0: no frame for 1 s")) << car.log();
  for (std::size_t k = 20; k < 40; ++k) ASSERT_TRUE(session.publish(frameOf(frames[k], "cam0")));
  ASSERT_TRUE(session.endStream(endOf("cam0")));
  ASSERT_EQ(session.finish(), 0) << session.log();
  const auto got = framesOf(session.received(), "cam0");
  ASSERT_EQ(got.size(), 41u) << session.log();
  for (std::size_t k = 0; k < 40; ++k) EXPECT_EQ(got[k].frame(), frames[k].number);
  EXPECT_EQ(session.stats().value("failovers", 0), 1) << session.log();
  car.signal(SIGINT);
  ASSERT_EQ(car.wait(10s), 0) << car.log();
  const auto solver = readStats(dir / "car.json");
  EXPECT_EQ(count(solver, "expired_streams"), 1u) << car.log();
  // The first refused frame makes the tracker fail over; the frames already in flight behind it
  // (up to cort-tracker's default --pipeline-depth, 16) are refused too, and solved locally.
  EXPECT_GE(count(solver, "refused_expired"), 1u);
  EXPECT_LE(count(solver, "refused_expired"), 16u);
  EXPECT_NE(car.log().find("refused: cort/group/Car/frames stream 'cam0' run 0 frame 20: this run expired here"),
            std::string::npos)
      << car.log();
}

}  // namespace
