// Tracker::submit / collect (pipelining for remote groups) with fake remote solvers in this
// process: at any depth the tracks are step()'s, frame by frame; a remote that fails with frames
// in flight costs no frame and gives the same tracks as the same failure without pipelining; a
// hand-back and a submit failure too; the limits check that needs exact track counts waits for
// the frames in flight instead of refusing a frame step() would take.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/failover_solver.hpp"
#include "cort/tracker/tracker.hpp"
#include "unit/busy_scene.hpp"
#include "unit/track_report_checks.hpp"

namespace cort {
namespace {

using testing::expectSameReports;

// The frame the test is handing the Tracker (submit(), or step()): the fake remotes' clock, so
// "ready from frame M" means from the submission of frame M on, at any depth.
std::int64_t g_submitting = 0;

// What a fake remote does.
struct Script {
  std::set<std::int64_t> fail_step;    // the answer to these frames never comes
  std::set<std::int64_t> fail_submit;  // these frames cannot be sent (the remote keeps the others)
  std::set<std::int64_t> ready_from;   // a new remote is ready from each of these submissions on
  std::int64_t failed_at = -1;         // the last failure (a frame number)
  std::size_t most_in_flight = 0;      // frames submitted and not yet stepped, at most
  std::vector<std::string>* calls = nullptr;  // when set: "flush" and "step F" appended, in order
};

// A ClassSolver here that answers frames in submission order. A failed step loses it and every
// frame in flight (the remote process is gone): the next use starts a fresh one.
class PipelinedFake final : public RemoteGroupSolver {
 public:
  PipelinedFake(ClassGroup group, const TrackerConfig& config, Script& script)
      : group_(std::move(group)), config_(config), script_(script) {}

  void submit(const Frame& frame, const std::vector<int>&) override {
    if (script_.fail_submit.count(frame.number) != 0) {
      script_.failed_at = frame.number;
      throw SolverUnavailable("cannot publish");
    }
    in_flight_.push_back(frame.number);
    script_.most_in_flight = std::max(script_.most_in_flight, in_flight_.size());
  }
  void flush() override {
    if (script_.calls) script_.calls->push_back("flush");
  }
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override {
    if (script_.calls) script_.calls->push_back("step " + std::to_string(frame.number));
    if (in_flight_.empty()) submit(frame, detections);
    EXPECT_EQ(in_flight_.front(), frame.number) << "steps come in submission order";
    in_flight_.erase(in_flight_.begin());
    if (script_.fail_step.count(frame.number) != 0) {
      script_.failed_at = frame.number;
      in_flight_.clear();
      if (solver_) lost_ = std::move(solver_);  // its last reports stay readable
      throw SolverUnavailable("no answer within 500 ms");
    }
    if (!solver_) solver_ = std::make_unique<ClassSolver>(group_, config_);
    lost_.reset();
    return solver_->step(frame, detections);
  }
  std::size_t trackCount() const override { return solver_ ? solver_->trackCount() : 0; }
  const StageTimings& timings() const override { return solver_ ? solver_->timings() : none_; }
  bool ready() override {
    const auto next = script_.ready_from.upper_bound(script_.failed_at);
    return next != script_.ready_from.end() && *next <= g_submitting;
  }

 private:
  ClassGroup group_;
  TrackerConfig config_;
  Script& script_;
  std::unique_ptr<ClassSolver> solver_, lost_;
  std::vector<std::int64_t> in_flight_;
  StageTimings none_;
};

struct Events final : FailoverObserver {
  explicit Events(std::vector<std::string>& log) : log(log) {}
  void onFailover(std::int64_t frame, const std::string& reason) override {
    log.push_back("failover " + std::to_string(frame) + ": " + reason);
  }
  void onHandBack(std::int64_t frame) override { log.push_back("hand-back " + std::to_string(frame)); }
  std::vector<std::string>& log;
};

TrackerConfig config() {
  TrackerConfig c;
  c.classes = test_support::kBusyClasses;
  c.lifecycle.in_patience = 1;
  return c;
}

// A Tracker whose every group is remote, following scripts[g].
struct RemoteTracker {
  std::unique_ptr<Tracker> tracker;
  std::vector<Script> scripts;
  std::vector<std::string> events;

  explicit RemoteTracker(const TrackerConfig& c, std::size_t depth) : tracker(std::make_unique<Tracker>(c)) {
    scripts.resize(tracker->groups().size());
    Tracker* t = tracker.get();
    for (std::size_t g = 0; g < scripts.size(); ++g) {
      tracker->replaceGroupSolver(
          g, std::make_unique<FailoverSolver>(std::make_unique<PipelinedFake>(t->group(g), t->config(), scripts[g]),
                                              [t, g] { return t->makeLocalSolver(g); }, std::make_unique<Events>(events)));
    }
    tracker->setMaxInFlight(depth);
  }
};

// One run's outcome per frame: its tracks, or "refused" (FrameRefused's message).
struct Outcome {
  std::int64_t frame = 0;
  std::vector<TrackReport> tracks;
  std::string refused;
};

std::vector<Outcome> stepped(Tracker& tracker, const std::vector<Frame>& frames) {
  std::vector<Outcome> out;
  for (const Frame& f : frames) {
    Outcome o;
    o.frame = f.number;
    g_submitting = f.number;
    try {
      o.tracks = tracker.step(f).tracks;
    } catch (const FrameRefused& e) {
      o.refused = e.what();
    }
    out.push_back(std::move(o));
  }
  return out;
}

// Submits as far ahead as the tracker takes, collecting in order (how cort-tracker drives it).
std::vector<Outcome> pipelined(Tracker& tracker, const std::vector<Frame>& frames) {
  std::vector<Outcome> out;
  std::vector<std::size_t> in_flight;  // indices into out
  const auto collectOne = [&] {
    const FrameResult& r = tracker.collect();
    Outcome& o = out[in_flight.front()];
    EXPECT_EQ(r.frame, o.frame) << "results in frame order";
    o.tracks = r.tracks;
    in_flight.erase(in_flight.begin());
  };
  for (const Frame& f : frames) {
    out.push_back(Outcome{f.number, {}, {}});
    g_submitting = f.number;
    try {
      while (!tracker.submit(f)) collectOne();
      in_flight.push_back(out.size() - 1);
    } catch (const FrameRefused& e) {
      EXPECT_EQ(tracker.inFlight(), in_flight.size()) << "a refused frame changes nothing";
      out.back().refused = e.what();
    }
  }
  while (!in_flight.empty()) collectOne();
  return out;
}

void expectSameOutcomes(const std::vector<Outcome>& got, const std::vector<Outcome>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const std::string where = "frame " + std::to_string(want[i].frame);
    EXPECT_EQ(got[i].frame, want[i].frame);
    EXPECT_EQ(got[i].refused, want[i].refused) << where;
    expectSameReports(got[i].tracks, want[i].tracks, where);
    if (::testing::Test::HasFailure()) return;
  }
}

// Ids ascending and unique per frame, and an id deleted never comes back.
void expectUniqueIds(const std::vector<Outcome>& run) {
  std::set<std::uint64_t> deleted;
  for (const Outcome& o : run) {
    for (std::size_t i = 0; i < o.tracks.size(); ++i) {
      const TrackReport& t = o.tracks[i];
      if (i > 0) {
        ASSERT_LT(o.tracks[i - 1].id, t.id) << "frame " << o.frame;
      }
      ASSERT_EQ(deleted.count(t.id), 0u) << "frame " << o.frame << ": id " << t.id << " came back";
      if (t.state == TrackState::Deleted) deleted.insert(t.id);
    }
  }
}

TEST(TrackerPipeline, AnyDepthGivesTheTracksOfStep) {
  const auto scene = test_support::busyScene(5, 200);
  Tracker local(config());
  const auto want = stepped(local, scene.detections.frames);
  for (std::size_t depth : {1u, 2u, 3u, 8u, 64u}) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    RemoteTracker remote(config(), depth);
    expectSameOutcomes(pipelined(*remote.tracker, scene.detections.frames), want);
    EXPECT_TRUE(remote.events.empty());
    std::size_t most = 0;
    for (const Script& s : remote.scripts) most = std::max(most, s.most_in_flight);
    EXPECT_EQ(most, depth) << "the depth is used and bounds the frames in flight";
  }
}

// Batching (GroupSolver::flush): a remote may hold submitted frames back to send them together;
// collect() flushes every group (through its FailoverSolver) before any group waits for its
// answer, so that every group's frames are on their way first, whatever the order of groups.
TEST(TrackerPipeline, CollectFlushesEveryGroupBeforeAnyGroupWaits) {
  const auto scene = test_support::busyScene(6, 10);
  const std::vector<Frame>& frames = scene.detections.frames;
  RemoteTracker remote(config(), 4);
  std::vector<std::string> calls;
  for (Script& s : remote.scripts) s.calls = &calls;
  const std::size_t groups = remote.scripts.size();
  ASSERT_GE(groups, 2u);
  for (std::size_t i = 0; i < 3; ++i) {
    g_submitting = frames[i].number;
    ASSERT_TRUE(remote.tracker->submit(frames[i]));
  }
  EXPECT_TRUE(calls.empty()) << "submit sends nothing by itself";
  for (std::size_t i = 0; i < 3; ++i) {
    calls.clear();
    (void)remote.tracker->collect();
    ASSERT_GE(calls.size(), groups);
    for (std::size_t k = 0; k < groups; ++k) EXPECT_EQ(calls[k], "flush") << "call " << k << " of collect " << i;
    for (std::size_t k = groups; k < calls.size(); ++k)
      EXPECT_EQ(calls[k], "step " + std::to_string(frames[i].number)) << "call " << k << " of collect " << i;
  }
}

TEST(TrackerPipeline, ARemoteThatFailsWithFramesInFlightLosesNoFrame) {
  // The Car group's answer to frame 40 never comes while frames 41.. are in flight; the
  // Pedestrian group's solver fails at 90, comes back at 120 and fails again on its first frame.
  const auto scene = test_support::busyScene(9, 200);
  const auto script = [](RemoteTracker& r) {
    r.scripts[0].fail_step = {40};
    r.scripts[0].ready_from = {100};
    r.scripts[2].fail_step = {90, 120};
    r.scripts[2].ready_from = {120, 150};
  };
  RemoteTracker unpipelined(config(), 1);
  script(unpipelined);
  const auto want = stepped(*unpipelined.tracker, scene.detections.frames);
  // Up to the 30 frames between a failure and the next ready_from, the same switches at the same
  // frames (a hand-back is decided at a submission after the failure was seen).
  for (std::size_t depth : {2u, 8u, 30u}) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    RemoteTracker remote(config(), depth);
    script(remote);
    const auto got = pipelined(*remote.tracker, scene.detections.frames);
    for (const Outcome& o : got) EXPECT_TRUE(o.refused.empty()) << "frame " << o.frame;
    expectSameOutcomes(got, want);  // every frame, the same tracks as without pipelining
    expectUniqueIds(got);
    EXPECT_EQ(remote.events, unpipelined.events);
    EXPECT_EQ(remote.events,
              (std::vector<std::string>{"failover 40: no answer within 500 ms", "failover 90: no answer within 500 ms",
                                        "hand-back 100", "hand-back 120", "failover 120: no answer within 500 ms",
                                        "hand-back 150"}));
  }
  // Deeper, the frames in flight at a failure were all given to the remote before it was seen to
  // fail: they are solved locally, and the group goes back at the first frame submitted after
  // that (here 40 + 64 and 90 + 64). Still every frame, unique ids.
  RemoteTracker deep(config(), 64);
  script(deep);
  const auto got = pipelined(*deep.tracker, scene.detections.frames);
  ASSERT_EQ(got.size(), scene.detections.frames.size());
  for (const Outcome& o : got) EXPECT_TRUE(o.refused.empty()) << "frame " << o.frame;
  expectUniqueIds(got);
  for (std::size_t i = 0; i < 40; ++i) expectSameReports(got[i].tracks, want[i].tracks, "frame " + std::to_string(i));
  EXPECT_EQ(deep.events, (std::vector<std::string>{"failover 40: no answer within 500 ms",
                                                   "failover 90: no answer within 500 ms", "hand-back 104",
                                                   "hand-back 154"}));
}

TEST(TrackerPipeline, ASubmitFailureWithFramesInFlightFailsOverAtThatFrame) {
  const auto scene = test_support::busyScene(2, 80);
  RemoteTracker unpipelined(config(), 1);
  unpipelined.scripts[0].fail_submit = {30};
  const auto want = stepped(*unpipelined.tracker, scene.detections.frames);
  RemoteTracker remote(config(), 8);
  remote.scripts[0].fail_submit = {30};
  expectSameOutcomes(pipelined(*remote.tracker, scene.detections.frames), want);
  EXPECT_EQ(remote.events, (std::vector<std::string>{"failover 30: cannot publish"}));
}

TEST(TrackerPipeline, TheCostLimitWaitsForTheFramesInFlightInsteadOfRefusing) {
  // A limit that some frames exceed on the exact track counts and many more would on the bound
  // (tracks after the last collected frame plus the detections in flight).
  const auto scene = test_support::busyScene(4, 120);
  TrackerConfig c = config();
  std::vector<Outcome> want;
  // The lowest limit (of a few) that takes most frames and still refuses some.
  for (int cells = 16; cells <= 200; cells += 4) {
    c.limits.max_cost_cells = cells;
    Tracker local(c);
    want = stepped(local, scene.detections.frames);
    const auto refused = std::count_if(want.begin(), want.end(), [](const Outcome& o) { return !o.refused.empty(); });
    if (refused > 0 && refused < static_cast<long>(want.size()) / 4) break;
  }
  const auto refused = std::count_if(want.begin(), want.end(), [](const Outcome& o) { return !o.refused.empty(); });
  ASSERT_GT(refused, 0) << "the limit refuses some frames";
  ASSERT_LT(refused, static_cast<long>(want.size()) / 4) << "and takes most";
  for (std::size_t depth : {4u, 16u}) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    RemoteTracker remote(c, depth);
    expectSameOutcomes(pipelined(*remote.tracker, scene.detections.frames), want);
  }
}

TEST(TrackerPipeline, MisuseIsAProgrammingErrorAndChangesNothing) {
  const auto scene = test_support::busyScene(1, 5);
  Tracker t(config());
  EXPECT_THROW(t.collect(), std::logic_error);
  EXPECT_THROW(t.setMaxInFlight(0), std::invalid_argument);
  EXPECT_THROW(t.setMaxInFlight(Tracker::kMaxInFlight + 1), std::invalid_argument);
  t.setMaxInFlight(2);
  const auto& frames = scene.detections.frames;
  ASSERT_TRUE(t.submit(frames[0]));
  ASSERT_TRUE(t.submit(frames[1]));
  EXPECT_FALSE(t.submit(frames[2])) << "full at depth 2";
  EXPECT_THROW(t.step(frames[2]), std::logic_error);
  EXPECT_THROW(t.prepare(frames[2]), std::logic_error);
  EXPECT_THROW(t.replaceGroupSolver(0, t.makeLocalSolver(0)), std::logic_error);
  EXPECT_EQ(t.inFlight(), 2u);
  EXPECT_EQ(t.collect().frame, frames[0].number);
  EXPECT_EQ(t.collect().frame, frames[1].number);
  EXPECT_EQ(t.step(frames[2]).frame, frames[2].number);
}

}  // namespace
}  // namespace cort
