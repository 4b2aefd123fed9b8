// cort/group/<group>/state on the wire (cort/dds/group_state.hpp): a ClassSolver's snapshot
// survives the message exactly (filters, votes, appearance rings, counters), and a malformed
// state, alone or as a hand-back's GroupFrame.resume, is refused naming the topic, the stream,
// the track and the field, before anything is allocated from its sizes.

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/dds/convert.hpp"
#include "cort/dds/group_state.hpp"
#include "cort/tracker/class_solver.hpp"
#include "unit/voting_scene.hpp"
#include "support/thrown_message.hpp"

namespace cort {
namespace {

std::string errorOf(const std::function<void()>& f) {
  return cort::testing::thrownMessage<std::invalid_argument>(f, "(no error)");
}

const ClassGroup& kAll = testing::kVotingGroup;

TrackerConfig config() {
  TrackerConfig c;
  c.classes = testing::kVotingClasses;
  c.lifecycle = {1, 8};
  c.stage2.history = 30;
  return c;
}

// A solver 40 frames into a scene with embeddings and class flicker: votes, full and partly
// filled appearance rings, tentative and effective tracks.
ClassSolver busySolver() {
  const auto scene = testing::votingScene(40, /*seed=*/3, {5, 2, 4, 2}, /*embedding_dim=*/6);
  ClassSolver solver(kAll, config());
  for (const Frame& f : scene.detections.frames) solver.step(f, testing::everyDetection(f));
  return solver;
}

msg::GroupState busyState() { return dds::toGroupStateMessage(busySolver().snapshot(), "cam0", 2, "all", 77); }

TEST(GroupState, ASnapshotSurvivesTheMessageExactly) {
  const ClassSolver solver = busySolver();
  const GroupSnapshot want = solver.snapshot();
  ASSERT_GT(want.tracks.size(), 3u);
  const msg::GroupState m = dds::toGroupStateMessage(want, "cam0", 2, "all", 77);
  EXPECT_EQ(m.stream().to_string(), "cam0");
  EXPECT_EQ(m.run(), 2u);
  EXPECT_EQ(m.config_fingerprint(), 77u);
  EXPECT_NO_THROW(dds::validate(m));
  const GroupSnapshot got = dds::toGroupSnapshot(m);
  EXPECT_EQ(got.next_local_id, want.next_local_id);
  EXPECT_EQ(got.last_frame, want.last_frame);
  EXPECT_EQ(got.stepped, want.stepped);
  ASSERT_EQ(got.tracks.size(), want.tracks.size());
  std::size_t partly_filled = 0;
  for (std::size_t k = 0; k < want.tracks.size(); ++k) {
    const TrackSnapshot &a = got.tracks[k], &b = want.tracks[k];
    SCOPED_TRACE("track " + std::to_string(k));
    EXPECT_EQ(a.local_id, b.local_id);
    EXPECT_EQ(a.state, b.state);
    EXPECT_EQ(a.covariance, b.covariance);
    EXPECT_EQ(a.observed_state, b.observed_state);
    EXPECT_EQ(a.observed_covariance, b.observed_covariance);
    EXPECT_EQ(a.lifecycle, b.lifecycle);
    EXPECT_EQ(a.in_counter, b.in_counter);
    EXPECT_EQ(a.age, b.age);
    EXPECT_EQ(a.hits, b.hits);
    EXPECT_EQ(a.misses, b.misses);
    EXPECT_EQ(a.votes, b.votes);
    EXPECT_EQ(a.embedding_capacity, b.embedding_capacity);
    EXPECT_EQ(a.embedding_dimension, b.embedding_dimension);
    EXPECT_EQ(a.embedding_size, b.embedding_size);
    EXPECT_EQ(a.embedding_next, b.embedding_next);
    EXPECT_EQ(a.embeddings, b.embeddings);
    EXPECT_EQ(a.last_detection, b.last_detection);
    EXPECT_EQ(a.last_score, b.last_score);
    partly_filled += b.embedding_size < b.embedding_capacity ? 1 : 0;
    // Only the filled rows travel.
    EXPECT_EQ(m.tracks()[k].embeddings().size(),
              static_cast<std::size_t>(b.embedding_size) * static_cast<std::size_t>(b.embedding_dimension));
  }
  // A solver restored from it is the original's twin.
  ClassSolver twin(kAll, config());
  twin.restore(got);
  EXPECT_EQ(twin.trackCount(), solver.trackCount());
  EXPECT_GT(partly_filled, 0u) << "a partly filled ring must be among them";
}

TEST(GroupState, AMalformedStateIsRefusedNamingTheField) {
  const std::string at = "cort/group/all/state stream 'cam0' after frame 39: ";
  auto bad = [&](const std::function<void(msg::GroupState&)>& change) {
    msg::GroupState m = busyState();
    change(m);
    return errorOf([&] { dds::validate(m); });
  };
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[1].local_id(m.tracks()[0].local_id()); }),
            at + "tracks[1].local_id " + std::to_string(busyState().tracks()[0].local_id()) +
                " is not ascending, or not below next_local_id " + std::to_string(busyState().next_local_id()));
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[0].lifecycle(msg::TRACK_DELETED); }),
            at + "tracks[0].lifecycle is neither tentative nor effective");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[2].kalman_covariance()[9] = std::nan(""); }),
            at + "tracks[2]: a filter value is not finite");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[0].votes()[0] = std::numeric_limits<double>::infinity(); }),
            at + "tracks[0]: a vote is not finite");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[0].embedding_capacity(dds::kMaxEmbeddingHistory + 1); }),
            at + "tracks[0].embedding_capacity 1025 is above the limit of 1024");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[0].embedding_dimension(dds::kMaxEmbeddingDimension + 1); }),
            at + "tracks[0].embedding_dimension 4097 is above the limit of 4096");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[0].embeddings().push_back(1.0f); }).rfind(at + "tracks[0].embeddings: ", 0),
            0u);
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[0].embedding_next(m.tracks()[0].embedding_capacity()); }),
            at + "tracks[0].embedding_next 30 is not below the capacity 30");
  // Huge but individually legal histories: refused before anything is allocated from them.
  EXPECT_EQ(bad([](msg::GroupState& m) {
              for (auto& t : m.tracks()) {
                t.embedding_capacity(dds::kMaxEmbeddingHistory);
                t.embedding_dimension(dds::kMaxEmbeddingDimension);
                t.embeddings().clear();
                t.embedding_next(0);
              }
            }),
            at + "the appearance histories hold more than 16777216 values");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[3].last_score(std::nanf("")); }), at + "tracks[3].last_score is not finite");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.tracks()[3].last_detection().x2(std::nan("")); }),
            at + "tracks[3].last_detection.x2 is NaN");
  EXPECT_EQ(bad([](msg::GroupState& m) { m.group(""); }), "cort/group//state stream 'cam0' after frame 39: group is empty");
  EXPECT_EQ(bad([](msg::GroupState&) {}), "(no error)");
}

TEST(GroupState, AHandBacksStateMustPrecedeItsBatchOfItsOwnStream) {
  Frame frame;
  frame.number = 40;
  frame.detections.push_back({0, 0.9f, Box{10, 10, 50, 40}});
  auto batch = dds::toGroupFrameMessage(frame, {0}, "cam0", "all");
  batch.run(2);
  batch.config_fingerprint(77);
  batch.resume().push_back(busyState());
  EXPECT_NO_THROW(dds::validate(batch));
  const std::string at = "cort/group/all/frames frame 40: ";
  auto resumed = batch;
  resumed.frames()[0].frame(39);
  EXPECT_EQ(errorOf([&] { dds::validate(resumed); }),
            "cort/group/all/frames frame 39: resume is a state after frame 39, not before the batch's first frame");
  resumed = batch;
  resumed.resume()[0].stream("cam1");
  EXPECT_EQ(errorOf([&] { dds::validate(resumed); }), at + "resume is of another stream, run, group or configuration");
  resumed = batch;
  resumed.config_fingerprint(78);
  EXPECT_EQ(errorOf([&] { dds::validate(resumed); }), at + "resume is of another stream, run, group or configuration");
  resumed = batch;
  resumed.frames().clear();
  EXPECT_EQ(errorOf([&] { dds::validate(resumed); }), "cort/group/all/frames: resume without a frame");
  resumed = batch;
  resumed.resume()[0].tracks()[0].lifecycle(msg::TRACK_DELETED);
  EXPECT_EQ(errorOf([&] { dds::validate(resumed); }),
            "cort/group/all/state stream 'cam0' after frame 39: tracks[0].lifecycle is neither tentative nor effective");
}

}  // namespace
}  // namespace cort
