// FailoverSolver with Recovery::On over a fake remote that publishes its state every few frames
// (as cort-solver --state-period does): a failover goes on from the newest state plus the frames
// since, and a hand-back carries the local tracks to the remote, so the group reports exactly
// what one uninterrupted solver reports, ids included, with nothing replaced(). Without a usable
// state (none, tampered, too old) the group restarts empty and the observer is told why; the
// frames kept for a replay are bounded.

#include <algorithm>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/failover_solver.hpp"
#include "cort/tracker/tracker.hpp"
#include "unit/track_report_checks.hpp"
#include "unit/voting_scene.hpp"

namespace cort {
namespace {

using testing::everyDetection;
using testing::expectSameReports;
using testing::votingScene;

struct RemoteScript {
  std::set<std::int64_t> fail_step;    // step() of these frames throws
  std::set<std::int64_t> fail_submit;  // submit() of these frames throws
  std::set<std::int64_t> ready_from;   // a new remote is ready from each of these frames on
  int state_period = 4;                // a state after every N frames solved (0: never)
  std::set<std::int64_t> tamper;       // the states after these frames are published wrong
  bool carries_states = true;          // resumeFrom() is accepted
  std::int64_t now = 0;
  std::int64_t failed_at = -1;
  int resumed = 0;                     // remotes started from a handed-back state
};

// A remote that is a ClassSolver here and publishes its state every state_period frames. The
// states outlive the remote (they are on a TRANSIENT_LOCAL topic); a failure loses the remote.
class StatefulRemote final : public RemoteGroupSolver {
 public:
  StatefulRemote(ClassGroup group, const TrackerConfig& config, RemoteScript& script)
      : group_(std::move(group)), config_(config), script_(script) {}

  void submit(const Frame& frame, const std::vector<int>&) override {
    startOverIfGone();
    if (script_.fail_submit.count(frame.number) != 0) {
      // The remote is gone from this frame on; the frames sent before it may still be answered.
      script_.failed_at = script_.now;
      gone_ = true;
      throw SolverUnavailable("cannot publish");
    }
  }
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override {
    if (script_.fail_step.count(frame.number) != 0) lose("no answer within 500 ms");
    if (!solver_) {
      solver_ = std::make_unique<ClassSolver>(group_, config_);
      if (pending_) {
        solver_->restore(*pending_);
        ++script_.resumed;
      }
      pending_.reset();
      since_ = 0;
    }
    const std::vector<TrackReport>& r = solver_->step(frame, detections);
    if (script_.state_period > 0 && ++since_ >= script_.state_period) {
      since_ = 0;
      GroupSnapshot s = solver_->snapshot();
      if (script_.tamper.count(frame.number) != 0 && !s.tracks.empty()) s.tracks.front().state[0] += 7.0;
      states_.push_back(std::move(s));
    }
    return r;
  }
  std::size_t trackCount() const override { return solver_ ? solver_->trackCount() : 0; }
  const StageTimings& timings() const override { return solver_ ? solver_->timings() : none_; }
  bool ready() override {
    const auto next = script_.ready_from.upper_bound(script_.failed_at);
    return next != script_.ready_from.end() && *next <= script_.now;
  }
  std::optional<GroupSnapshot> stateBefore(std::int64_t frame) override {
    for (auto s = states_.rbegin(); s != states_.rend(); ++s)
      if (s->last_frame < frame) return *s;
    return std::nullopt;
  }
  std::optional<std::int64_t> stateFrameAtMost(std::int64_t frame) override {
    for (auto s = states_.rbegin(); s != states_.rend(); ++s)
      if (s->last_frame <= frame) return s->last_frame;
    return std::nullopt;
  }
  bool resumeFrom(const GroupSnapshot& state) override {
    startOverIfGone();
    if (!script_.carries_states) return false;
    pending_ = state;
    return true;
  }

 private:
  // The first use after a failure to send is a new remote (a hand-back).
  void startOverIfGone() {
    if (!gone_) return;
    gone_ = false;
    if (solver_) lost_ = std::move(solver_);
  }
  [[noreturn]] void lose(const std::string& reason) {
    script_.failed_at = script_.now;
    if (solver_) lost_ = std::move(solver_);  // its last reports stay readable
    pending_.reset();
    throw SolverUnavailable(reason);
  }
  ClassGroup group_;
  TrackerConfig config_;
  RemoteScript& script_;
  std::unique_ptr<ClassSolver> solver_, lost_;
  std::optional<GroupSnapshot> pending_;
  std::vector<GroupSnapshot> states_;
  int since_ = 0;
  bool gone_ = false;
  StageTimings none_;
};

struct EventLog final : FailoverObserver {
  explicit EventLog(std::vector<std::string>& events) : events(events) {}
  void onFailover(std::int64_t frame, const std::string&) override { events.push_back("failover " + std::to_string(frame)); }
  void onHandBack(std::int64_t frame) override { events.push_back("hand-back " + std::to_string(frame)); }
  void onStateRecovered(std::int64_t frame, std::int64_t state_frame, std::size_t replayed) override {
    events.push_back("recovered " + std::to_string(frame) + " from " + std::to_string(state_frame) + " replaying " +
                     std::to_string(replayed));
  }
  void onStateLost(std::int64_t frame, const std::string& reason) override {
    events.push_back("lost " + std::to_string(frame) + ": " + reason);
  }
  void onNothingToRecover(std::int64_t frame) override { events.push_back("nothing " + std::to_string(frame)); }
  void onStateHandedBack(std::int64_t frame, bool carried) override {
    events.push_back("handed " + std::to_string(frame) + (carried ? " carried" : " empty"));
  }
  std::vector<std::string>& events;
};

TrackerConfig config() {
  TrackerConfig c;
  c.classes = testing::kVotingClasses;
  c.lifecycle = {/*in_patience=*/1, /*out_patience=*/8};
  c.output.dead_reckoned = true;
  c.stage2.history = 4;
  return c;
}

synth::Scene scene(int frames, std::uint32_t seed = 7) { return votingScene(frames, seed); }

const ClassGroup& kAll = testing::kVotingGroup;

struct Harness {
  RemoteScript script;
  std::vector<std::string> events;
  std::unique_ptr<FailoverSolver> solver;

  explicit Harness(Recovery recovery = Recovery::On) {
    solver = std::make_unique<FailoverSolver>(std::make_unique<StatefulRemote>(kAll, config(), script),
                                              [] { return std::make_unique<ClassSolver>(kAll, config()); },
                                              std::make_unique<EventLog>(events), recovery);
  }
};

// Steps every frame through `h` with `depth` frames submitted ahead, and checks each frame's
// reports against one uninterrupted ClassSolver's (same ids) and that nothing is replaced.
void expectUninterrupted(Harness& h, const std::vector<Frame>& frames, std::size_t depth) {
  ClassSolver plain(kAll, config());
  std::vector<std::vector<int>> detections;
  for (const Frame& f : frames) detections.push_back(everyDetection(f));
  std::size_t submitted = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    h.script.now = frames[f].number;
    while (submitted < frames.size() && submitted < f + depth) {
      h.solver->submit(frames[submitted], detections[submitted]);
      ++submitted;
    }
    const std::vector<TrackReport>& got = h.solver->step(frames[f], detections[f]);
    expectSameReports(got, plain.step(frames[f], detections[f]), "reports");
    EXPECT_EQ(h.solver->replaced(), nullptr) << "nothing is replaced: the tracks carry over";
    ASSERT_FALSE(::testing::Test::HasFailure());
  }
}

TEST(FailoverRecovery, AFailoverGoesOnFromTheNewestStateWithTheSameIds) {
  Harness h;
  h.script.fail_step = {10};
  expectUninterrupted(h, scene(40).detections.frames, 1);
  // States after frames 3 and 7 (every 4th frame solved): frame 10 goes on from 7, replaying 8, 9.
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 10", "recovered 10 from 7 replaying 2"}));
  EXPECT_FALSE(h.solver->remote());
}

TEST(FailoverRecovery, AHandBackCarriesTheTracksToTheRemoteAndALaterFailoverGoesOnAgain) {
  for (std::size_t depth : {1, 4}) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    Harness h;
    h.script.fail_step = {10, 19, 40};
    h.script.fail_submit = {30};
    h.script.ready_from = {15, 25, 33};
    expectUninterrupted(h, scene(60).detections.frames, depth);
    EXPECT_EQ(h.script.resumed, 3) << "each hand-back started the remote from the local tracks";
    EXPECT_FALSE(h.solver->remote()) << "no remote came back after 40";
    // The remote handed back at 15 publishes a state after its 4th frame, 18: frame 19 goes on
    // from it. At 30 (a failure to send) the one back at 25 published one after 28, and at 40 the
    // one back at 33 one after 36.
    const std::vector<std::string> want = {"failover 10",    "recovered 10 from 7 replaying 2",
                                           "hand-back 15",   "handed 15 carried",
                                           "failover 19",    "recovered 19 from 18 replaying 0",
                                           "hand-back 25",   "handed 25 carried",
                                           "failover 30",    "recovered 30 from 28 replaying 1",
                                           "hand-back 33",   "handed 33 carried",
                                           "failover 40",    "recovered 40 from 36 replaying 3"};
    if (depth == 1) {
      EXPECT_EQ(h.events, want);
    }
    // (Pipelined, the frames in flight at a failure differ, not the tracks.)
    EXPECT_EQ(std::count_if(h.events.begin(), h.events.end(),
                            [](const std::string& e) { return e.rfind("recovered", 0) == 0; }),
              4);
  }
}

TEST(FailoverRecovery, WithoutAStateTheGroupRestartsEmptyAndSaysWhy) {
  Harness h;
  h.script.state_period = 0;
  h.script.fail_step = {10};
  const auto frames = scene(20).detections.frames;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    h.script.now = frames[f].number;
    h.solver->step(frames[f], everyDetection(frames[f]));
    EXPECT_EQ(h.solver->replaced() != nullptr, f == 10) << "frame " << f;
  }
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 10",
                                                "lost 10: no state of the remote solver arrived before frame 10"}));
}

TEST(FailoverRecovery, WithoutAStateARemoteWithNoLiveTrackLosesNothing) {
  Harness h;
  h.script.state_period = 0;
  h.script.fail_step = {6};
  std::vector<Frame> frames(10);  // nothing seen yet (a class that has not appeared)
  for (std::size_t f = 0; f < frames.size(); ++f) {
    frames[f].number = static_cast<std::int64_t>(f);
    h.script.now = frames[f].number;
    EXPECT_TRUE(h.solver->step(frames[f], {}).empty());
  }
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 6", "nothing 6"}));
}

TEST(FailoverRecovery, AStateThatDoesNotReplayToTheRemotesAnswerIsNotUsed) {
  Harness h;
  h.script.fail_step = {10};
  h.script.tamper = {7};
  const auto frames = scene(20).detections.frames;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    h.script.now = frames[f].number;
    h.solver->step(frames[f], everyDetection(frames[f]));
    EXPECT_EQ(h.solver->replaced() != nullptr, f == 10) << "frame " << f;
  }
  ASSERT_EQ(h.events.size(), 2u);
  EXPECT_NE(h.events[1].find("lost 10: the state after frame 7 replayed to frame 9 does not give the remote's answer"),
            std::string::npos)
      << h.events[1];
}

TEST(FailoverRecovery, TheFramesKeptForAReplayAreBounded) {
  Harness h;
  h.script.state_period = 1000000;  // no state after the first frames: nothing lets frames go
  const std::int64_t last = static_cast<std::int64_t>(FailoverSolver::kMaxReplayFrames) + 40;
  h.script.fail_step = {last};
  const auto frames = scene(static_cast<int>(last) + 1).detections.frames;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    h.script.now = frames[f].number;
    h.solver->step(frames[f], everyDetection(frames[f]));
    ASSERT_LE(h.solver->replayFrames(), FailoverSolver::kMaxReplayFrames);
  }
  EXPECT_EQ(h.solver->replayFrames(), 0u) << "a failover lets them all go";
  ASSERT_EQ(h.events.size(), 2u);
  EXPECT_EQ(h.events[1], "lost " + std::to_string(last) + ": no state of the remote solver arrived before frame " +
                             std::to_string(last));
}

TEST(FailoverRecovery, AStateOlderThanTheFramesKeptIsNotUsed) {
  Harness h;
  h.script.state_period = 5;  // one state after frame 4, then the remote stops publishing
  const std::int64_t last = static_cast<std::int64_t>(FailoverSolver::kMaxReplayFrames) + 40;
  h.script.fail_step = {last};
  const auto frames = scene(static_cast<int>(last) + 1).detections.frames;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    h.script.now = frames[f].number;
    if (f == 5) h.script.state_period = 1000000;
    h.solver->step(frames[f], everyDetection(frames[f]));
  }
  ASSERT_EQ(h.events.size(), 2u);
  EXPECT_NE(h.events[1].find("the state after frame 4 is older than the frames kept for a replay"), std::string::npos)
      << h.events[1];
}

TEST(FailoverRecovery, ATransportThatCannotCarryAStateHandsBackEmpty) {
  Harness h;
  h.script.fail_step = {10};
  h.script.ready_from = {15};
  h.script.carries_states = false;
  const auto frames = scene(25).detections.frames;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    h.script.now = frames[f].number;
    h.solver->step(frames[f], everyDetection(frames[f]));
    EXPECT_EQ(h.solver->replaced() != nullptr, f == 15) << "frame " << f;
  }
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 10", "recovered 10 from 7 replaying 2", "hand-back 15",
                                                "handed 15 empty"}));
}

TEST(FailoverRecovery, RecoveryOffIgnoresTheStates) {
  Harness h(Recovery::Off);
  h.script.fail_step = {10};
  h.script.ready_from = {15};
  const auto frames = scene(25).detections.frames;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    h.script.now = frames[f].number;
    h.solver->step(frames[f], everyDetection(frames[f]));
    EXPECT_EQ(h.solver->replaced() != nullptr, f == 10 || f == 15) << "frame " << f;
  }
  EXPECT_EQ(h.script.resumed, 0);
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 10", "hand-back 15"}));
}

// Through a Tracker: remote groups that fail, fail to send and come back, with the frames
// pipelined, give exactly the tracks of a Tracker that solves everything itself.
TEST(FailoverRecovery, ATrackerWithFailingRemoteGroupsGivesTheLocalTracks) {
  const auto frames = scene(200, 11).detections.frames;
  TrackerConfig c = config();
  Tracker local(c), remote(c);
  remote.setMaxInFlight(3);
  std::vector<RemoteScript> scripts(remote.groups().size());
  std::vector<std::string> events;
  scripts[0].fail_step = {20, 71, 150};
  scripts[0].fail_submit = {50};
  scripts[0].ready_from = {35, 60, 120};
  if (scripts.size() > 1) {
    scripts.back().fail_step = {40};
    scripts.back().ready_from = {41};
    scripts.back().state_period = 3;
  }
  for (std::size_t g = 0; g < scripts.size(); ++g) {
    Tracker* t = &remote;
    remote.replaceGroupSolver(
        g, std::make_unique<FailoverSolver>(std::make_unique<StatefulRemote>(remote.group(g), c, scripts[g]),
                                            [t, g] { return t->makeLocalSolver(g); },
                                            std::make_unique<EventLog>(events)));
  }
  std::size_t submitted = 0, collected = 0;
  while (collected < frames.size()) {
    while (submitted < frames.size()) {
      for (auto& s : scripts) s.now = frames[submitted].number;
      if (!remote.submit(frames[submitted])) break;
      ++submitted;
    }
    const FrameResult& got = remote.collect();
    SCOPED_TRACE("frame " + std::to_string(frames[collected].number));
    expectSameReports(got.tracks, local.step(frames[collected]).tracks, "tracks");
    ASSERT_FALSE(::testing::Test::HasFailure());
    ++collected;
  }
  const auto recovered = std::count_if(events.begin(), events.end(),
                                       [](const std::string& e) { return e.rfind("recovered", 0) == 0; });
  EXPECT_EQ(recovered, std::count_if(events.begin(), events.end(),
                                     [](const std::string& e) { return e.rfind("failover", 0) == 0; }));
  EXPECT_GE(recovered, 4);
}

}  // namespace
}  // namespace cort
