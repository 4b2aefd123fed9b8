// FailoverSolver with a fake remote solver (a ClassSolver in this process that fails on command):
// a failed frame is solved locally, the old backend's tracks end once, a ready remote takes the
// group back, and through a Tracker the global ids stay unique and are never reused.

#include "cort/tracker/failover_solver.hpp"

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/tracker.hpp"
#include "unit/track_report_checks.hpp"

namespace cort {
namespace {

using testing::expectSameReports;

// What the test makes the fake remote do, and what it saw.
struct RemoteScript {
  std::set<std::int64_t> fail_step;    // step() of these frames throws
  std::set<std::int64_t> fail_submit;  // submit() of these frames throws
  std::set<std::int64_t> ready_from;   // a new remote is ready from each of these frames on
  std::int64_t now = 0;                // the frame being solved (set by the test)
  std::int64_t failed_at = -1;         // the last failure
  int submits = 0, steps = 0;
};

// A remote solver that is a ClassSolver here. A failure loses it (the remote process is gone):
// the next use starts a fresh one, as a newly started cort-solver would.
class FakeRemote final : public RemoteGroupSolver {
 public:
  FakeRemote(ClassGroup group, const TrackerConfig& config, RemoteScript& script)
      : group_(std::move(group)), config_(config), script_(script) {}

  void submit(const Frame& frame, const std::vector<int>&) override {
    ++script_.submits;
    if (script_.fail_submit.count(frame.number) != 0) lose("cannot publish");
  }
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override {
    ++script_.steps;
    if (script_.fail_step.count(frame.number) != 0) lose("no answer within 500 ms");
    if (!solver_) solver_ = std::make_unique<ClassSolver>(group_, config_);
    lost_.reset();
    return solver_->step(frame, detections);
  }
  std::size_t trackCount() const override { return solver_ ? solver_->trackCount() : 0; }
  const StageTimings& timings() const override { return solver_ ? solver_->timings() : none_; }
  // Ready once a ready_from frame after the last failure has come.
  bool ready() override {
    const auto next = script_.ready_from.upper_bound(script_.failed_at);
    return next != script_.ready_from.end() && *next <= script_.now;
  }

 private:
  [[noreturn]] void lose(const std::string& reason) {
    script_.failed_at = script_.now;
    if (solver_) lost_ = std::move(solver_);  // its last reports stay readable
    throw SolverUnavailable(reason);
  }
  ClassGroup group_;
  TrackerConfig config_;
  RemoteScript& script_;
  std::unique_ptr<ClassSolver> solver_, lost_;
  StageTimings none_;
};

struct EventLog final : FailoverObserver {
  explicit EventLog(std::vector<std::string>& events) : events(events) {}
  void onFailover(std::int64_t frame, const std::string& reason) override {
    events.push_back("failover " + std::to_string(frame) + ": " + reason);
  }
  void onHandBack(std::int64_t frame) override { events.push_back("hand-back " + std::to_string(frame)); }
  void onRemoteFrame(std::int64_t) override { ++remote_frames; }
  std::vector<std::string>& events;
  int remote_frames = 0;
};

TrackerConfig carConfig() {
  TrackerConfig c;
  c.classes = {"Car"};
  c.lifecycle = {/*in_patience=*/0, /*out_patience=*/3};
  return c;
}

const ClassGroup kCars{"Car", {0}};

// Three cars driving right, all detected every frame.
std::vector<Frame> threeCars(int frames) {
  std::vector<Frame> out;
  for (int i = 0; i < frames; ++i) {
    Frame f;
    f.number = i;
    for (int car = 0; car < 3; ++car) f.detections.push_back({0, 0.9f, Box::fromXywh(100 + 4.0 * i, 50 + 80.0 * car, 60, 40)});
    out.push_back(f);
  }
  return out;
}

const std::vector<int> kAll = {0, 1, 2};

struct Harness {
  RemoteScript script;
  std::vector<std::string> events;
  EventLog* log = nullptr;
  std::unique_ptr<FailoverSolver> solver;

  Harness() {
    auto observer = std::make_unique<EventLog>(events);
    log = observer.get();
    solver = std::make_unique<FailoverSolver>(std::make_unique<FakeRemote>(kCars, carConfig(), script),
                                              [] { return std::make_unique<ClassSolver>(kCars, carConfig()); },
                                              std::move(observer));
  }
  const std::vector<TrackReport>& step(const Frame& f, bool submit = true) {
    script.now = f.number;
    if (submit) solver->submit(f, kAll);
    return solver->step(f, kAll);
  }
};

// The reports `frames[from..]` give on a fresh ClassSolver: what a backend that took the group at
// `from` must report.
std::vector<std::vector<TrackReport>> freshFrom(const std::vector<Frame>& frames, std::size_t from) {
  ClassSolver s(kCars, carConfig());
  std::vector<std::vector<TrackReport>> out(frames.size());
  for (std::size_t f = from; f < frames.size(); ++f) out[f] = s.step(frames[f], kAll);
  return out;
}

std::vector<TrackReport> asEnded(std::vector<TrackReport> reports) {
  std::vector<TrackReport> out;
  for (TrackReport r : reports) {
    if (r.state == TrackState::Deleted) continue;
    r.state = TrackState::Deleted;
    r.detection_index = -1;
    r.stage = MatchStage::None;
    out.push_back(r);
  }
  return out;
}

TEST(FailoverSolver, AFailedFrameIsSolvedLocallyAndTheRemoteTracksEndOnce) {
  for (bool submit : {true, false}) {  // step() also works without submit()
    SCOPED_TRACE(submit ? "submit + step" : "step only");
    Harness h;
    h.script.fail_step = {5};
    const auto frames = threeCars(10);
    const auto remote = freshFrom(frames, 0), local = freshFrom(frames, 5);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      SCOPED_TRACE("frame " + std::to_string(f));
      const auto& got = h.step(frames[f], submit);
      if (f < 5) {
        EXPECT_TRUE(h.solver->remote());
        EXPECT_EQ(h.solver->replaced(), nullptr);
        expectSameReports(got, remote[f], "remote");
      } else {
        EXPECT_FALSE(h.solver->remote());
        expectSameReports(got, local[f], "local");  // ids restart at 1: the Tracker remaps them
        if (f == 5) {
          ASSERT_NE(h.solver->replaced(), nullptr);
          expectSameReports(*h.solver->replaced(), asEnded(remote[4]), "ended");
          EXPECT_EQ(h.solver->replaced()->size(), 3u);
        } else {
          EXPECT_EQ(h.solver->replaced(), nullptr) << "the remote tracks end once";
        }
      }
      EXPECT_EQ(h.solver->trackCount(), 3u);
    }
    EXPECT_EQ(h.events, (std::vector<std::string>{"failover 5: no answer within 500 ms"}));
    EXPECT_EQ(h.log->remote_frames, 5);
    EXPECT_EQ(h.script.steps, 6) << "nothing goes to the remote while it is not ready";
  }
}

TEST(FailoverSolver, AReadyRemoteGetsTheGroupBackStartingEmpty) {
  Harness h;
  h.script.fail_step = {3};
  h.script.ready_from = {7};
  const auto frames = threeCars(12);
  const auto remote1 = freshFrom(frames, 0), local = freshFrom(frames, 3), remote2 = freshFrom(frames, 7);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const auto& got = h.step(frames[f]);
    expectSameReports(got, f < 3 ? remote1[f] : f < 7 ? local[f] : remote2[f], "reports");
    EXPECT_EQ(h.solver->remote(), f < 3 || f >= 7);
    if (f == 3 || f == 7) {
      ASSERT_NE(h.solver->replaced(), nullptr);
      expectSameReports(*h.solver->replaced(), asEnded(f == 3 ? remote1[2] : local[6]), "ended");
    } else {
      EXPECT_EQ(h.solver->replaced(), nullptr);
    }
  }
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 3: no answer within 500 ms", "hand-back 7"}));
  EXPECT_EQ(h.log->remote_frames, 3 + 5);
}

TEST(FailoverSolver, ASubmitFailureFailsOverBeforeTheRemoteIsAsked) {
  Harness h;
  h.script.fail_submit = {2};
  const auto frames = threeCars(5);
  const auto local = freshFrom(frames, 2);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const auto& got = h.step(frames[f]);
    if (f >= 2) expectSameReports(got, local[f], "frame " + std::to_string(f));
  }
  EXPECT_EQ(h.script.steps, 2) << "frame 2's answer was never awaited";
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 2: cannot publish"}));
}

TEST(FailoverSolver, ARemoteThatFailsOnItsFirstFrameBackEndsTheLocalTracksOnce) {
  Harness h;
  h.script.fail_step = {3, 6};
  h.script.ready_from = {6};
  const auto frames = threeCars(9);
  const auto local1 = freshFrom(frames, 3), local2 = freshFrom(frames, 6);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const auto& got = h.step(frames[f]);
    if (f >= 6) expectSameReports(got, local2[f], "second local solver");
    if (f == 6) {
      ASSERT_NE(h.solver->replaced(), nullptr);
      expectSameReports(*h.solver->replaced(), asEnded(local1[5]), "the first local solver's tracks, once");
    }
  }
  EXPECT_EQ(h.events, (std::vector<std::string>{"failover 3: no answer within 500 ms", "hand-back 6",
                                                "failover 6: no answer within 500 ms"}));
}

TEST(FailoverSolver, RejectsANullRemoteOrFactory) {
  RemoteScript script;
  EXPECT_THROW(FailoverSolver(nullptr, [] { return std::make_unique<ClassSolver>(kCars, carConfig()); }),
               std::invalid_argument);
  EXPECT_THROW(FailoverSolver(std::make_unique<FakeRemote>(kCars, carConfig(), script), nullptr), std::invalid_argument);
}

// --- through a Tracker ------------------------------------------------------------------------

const std::vector<std::string> kClasses = {"Car", "Van", "Pedestrian", "Cyclist"};

synth::Scene busyScene(std::uint32_t seed, int frames) {
  synth::SceneSpec spec;
  spec.objects_per_class = {6, 2, 5, 3};
  spec.frames = frames;
  spec.seed = seed;
  return synth::generateScene(spec, ClassNames(kClasses));
}

TrackerConfig trackerConfig() {
  TrackerConfig c;
  c.classes = kClasses;
  c.lifecycle.in_patience = 1;
  return c;
}

// Gives group g of `tracker` a FailoverSolver over a FakeRemote following `script`.
void makeRemote(Tracker& tracker, std::size_t g, RemoteScript& script, std::vector<std::string>& events) {
  Tracker* t = &tracker;
  tracker.replaceGroupSolver(
      g, std::make_unique<FailoverSolver>(std::make_unique<FakeRemote>(tracker.group(g), tracker.config(), script),
                                          [t, g] { return t->makeLocalSolver(g); }, std::make_unique<EventLog>(events)));
}

TEST(TrackerWithFailover, RemoteSolversThatNeverFailGiveTheLocalTracks) {
  const auto scene = busyScene(3, 120);
  for (int threads : {1, 2, 8}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    TrackerConfig c = trackerConfig();
    c.threads = threads;
    c.parallel_min_pairs = 0;
    Tracker local(c), remote(c);
    std::vector<RemoteScript> scripts(remote.groups().size());
    std::vector<std::string> events;
    for (std::size_t g = 0; g < scripts.size(); ++g) makeRemote(remote, g, scripts[g], events);
    for (const Frame& f : scene.detections.frames) {
      for (auto& s : scripts) s.now = f.number;
      const std::vector<TrackReport> want = local.step(f).tracks;
      expectSameReports(remote.step(f).tracks, want, "frame " + std::to_string(f.number));
      ASSERT_FALSE(::testing::Test::HasFailure());
    }
    EXPECT_TRUE(events.empty());
  }
}

TEST(TrackerWithFailover, GlobalIdsStayUniqueAndAreNeverReusedOverSeveralSwitches) {
  const auto scene = busyScene(8, 200);
  Tracker tracker(trackerConfig());
  RemoteScript cars, pedestrians;
  cars.fail_step = {20, 71};
  cars.fail_submit = {50};
  cars.ready_from = {35, 70, 120};
  pedestrians.fail_step = {40};
  pedestrians.ready_from = {41};
  std::vector<std::string> events;
  makeRemote(tracker, 0, cars, events);
  makeRemote(tracker, 2, pedestrians, events);

  std::set<std::uint64_t> deleted;
  std::map<std::uint64_t, TrackReport> live;  // after the previous frame
  std::uint64_t max_id = 0;
  for (const Frame& f : scene.detections.frames) {
    cars.now = pedestrians.now = f.number;
    const FrameResult& r = tracker.step(f);
    SCOPED_TRACE("frame " + std::to_string(f.number));
    std::map<std::uint64_t, TrackReport> now;
    for (std::size_t i = 0; i < r.tracks.size(); ++i) {
      const TrackReport& t = r.tracks[i];
      if (i > 0) {
        ASSERT_LT(r.tracks[i - 1].id, t.id) << "ids ascending and unique";
      }
      ASSERT_EQ(deleted.count(t.id), 0u) << "id " << t.id << " came back after its deletion";
      // (An ended track's Deleted report repeats its last one, age included.)
      const auto before = live.find(t.id);
      if (before == live.end() || (t.age == 0 && t.state != TrackState::Deleted)) {
        EXPECT_GT(t.id, max_id) << "a new track (age " << t.age << ") gets a new id";
      } else if (t.state != TrackState::Deleted) {
        EXPECT_EQ(t.age, before->second.age + 1) << "id " << t.id << " goes on as another track";
      }
      max_id = std::max(max_id, t.id);
      if (t.state == TrackState::Deleted) {
        deleted.insert(t.id);
      } else {
        now[t.id] = t;
      }
    }
    // No track vanishes silently: each one alive before is in this frame, alive or Deleted.
    for (const auto& [id, t] : live) {
      const bool present = std::any_of(r.tracks.begin(), r.tracks.end(), [&](const TrackReport& x) { return x.id == id; });
      EXPECT_TRUE(present) << "id " << id << " vanished without a Deleted report";
    }
    live.swap(now);
  }
  EXPECT_EQ(events, (std::vector<std::string>{
                        "failover 20: no answer within 500 ms", "hand-back 35", "failover 40: no answer within 500 ms",
                        "hand-back 41", "failover 50: cannot publish", "hand-back 70",
                        "failover 71: no answer within 500 ms", "hand-back 120"}));
  EXPECT_GT(deleted.size(), 20u);
}

}  // namespace
}  // namespace cort
