#pragma once
// cort-tracker as a child process with this test process on both sides of it: the test publishes
// DetectionFrames (and EmbeddingFrames) exactly as it builds them, stamps and frame rates
// included, and collects every TrackFrame. The tracker runs with --wait-subscribers 1 (it
// subscribes to its input only once it sees this process's tracks reader) and --idle-timeout, so
// finish() returns once it exited after its last input, having waited for this process to
// acknowledge every TrackFrame. Also: the local cort::Tracker those frames must equal.

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/synth/synthetic_scene.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace cort::testing {

// A synthetic scene (cort-synth's generator) with embeddings.
inline synth::Scene syntheticScene(int frames, std::uint32_t seed) {
  synth::SceneSpec spec;
  spec.objects_per_class = {5, 4, 2};
  spec.frames = frames;
  spec.embedding_dim = 16;
  spec.seed = seed;
  return synth::generateScene(spec, syntheticClasses());
}

class TrackerSession {
 public:
  using DetectionsWriter = dds::Writer<msg::DetectionFrame, msg::DetectionFramePubSubType>;
  using EmbeddingsWriter = dds::Writer<msg::EmbeddingFrame, msg::EmbeddingFramePubSubType>;
  using TracksReader = dds::Reader<msg::TrackFrame, msg::TrackFramePubSubType>;

  // `args`: cort-tracker's options beyond domain, --stats, --wait-subscribers and --idle-timeout.
  // `max_streams`: the instances this process's endpoints hold (dds::EndpointQos::max_streams).
  TrackerSession(const std::string& name, int domain, const std::vector<std::string>& args, bool embeddings,
                 std::int32_t max_streams = dds::kDefaultMaxStreams)
      : dir_(scratchDir(name)), participant_(name, domain) {
    tracks_.emplace(participant_, dds::topic::kTracks, dds::tracksQos().withMaxStreams(max_streams), 1u << 16);
    detections_.emplace(participant_, dds::topic::kDetections, dds::detectionsQos().withMaxStreams(max_streams));
    if (embeddings) embeddings_.emplace(participant_, dds::topic::kEmbeddings, dds::embeddingsQos().withMaxStreams(max_streams));
    std::vector<std::string> argv = {CORT_TRACKER_BIN, "--domain", std::to_string(domain), "--stats",
                                     (dir_ / "tracker.json").string(), "--wait-subscribers", "1",
                                     "--wait-timeout", "30", "--idle-timeout", "3"};
    argv.insert(argv.end(), args.begin(), args.end());
    tracker_.emplace(argv, dir_ / "tracker.log");
  }

  // The tracker's input readers are matched (it matched our tracks reader before subscribing).
  bool ready() {
    return detections_->waitForReaders(1, std::chrono::seconds(30)) && tracks_->waitForWriters(1, std::chrono::seconds(30)) &&
           (!embeddings_ || embeddings_->waitForReaders(1, std::chrono::seconds(30)));
  }
  bool publish(const msg::DetectionFrame& detections) { return detections_->write(detections); }
  bool publish(const msg::EmbeddingFrame& embeddings) { return embeddings_ && embeddings_->write(embeddings); }
  // Publishes `end` (a stream's end_of_stream), waits for the acknowledgments, and unregisters the
  // stream's instance (as a publisher whose streams come and go must: docs/dds-interface.md).
  bool endStream(const msg::DetectionFrame& end) {
    const bool written = detections_->write(end);
    (void)detections_->waitForAcknowledgments(std::chrono::seconds(10));
    detections_->unregisterWhenAcknowledged(end);
    return written;
  }

  // Unregisters the stream `key` names on cort/detections once what was written is acknowledged,
  // without an end_of_stream: a publisher that stops a stream without saying so.
  void unregisterWhenAcknowledged(const msg::DetectionFrame& key) { detections_->unregisterWhenAcknowledged(key); }

  // Takes TrackFrames until `n` have come (true), or `timeout` passed.
  bool waitForTracks(std::size_t n, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (received_.size() < n && std::chrono::steady_clock::now() < deadline)
      if (auto m = tracks_->take(std::chrono::milliseconds(50))) received_.push_back(std::move(*m));
    return received_.size() >= n;
  }

  // Waits (bounded) for the tracker to exit, then takes every TrackFrame it published. Returns
  // its exit code.
  int finish() {
    (void)detections_->waitForAcknowledgments(std::chrono::seconds(20));
    if (embeddings_) (void)embeddings_->waitForAcknowledgments(std::chrono::seconds(20));
    const int code = tracker_->wait(std::chrono::seconds(60));
    while (auto m = tracks_->take(std::chrono::milliseconds(200))) received_.push_back(std::move(*m));
    stats_ = nlohmann::json::parse(readFile(dir_ / "tracker.json"), nullptr, false);
    if (!stats_.is_object()) stats_ = nlohmann::json::object();  // the checks then fail on the values
    return code;
  }

  const std::vector<msg::TrackFrame>& received() const { return received_; }
  const nlohmann::json& stats() const { return stats_; }
  std::string log() const { return tracker_->log(); }
  pid_t trackerPid() const { return tracker_->pid(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  dds::Participant participant_;
  std::optional<TracksReader> tracks_;
  std::optional<DetectionsWriter> detections_;
  std::optional<EmbeddingsWriter> embeddings_;
  std::optional<ChildProcess> tracker_;
  std::vector<msg::TrackFrame> received_;
  nlohmann::json stats_ = nlohmann::json::object();
};

// The service's TrackFrame for a frame equals the local tracker's result (boxes are doubles:
// exactly), up to the frame number (the service publishes the DetectionFrame's).
inline void expectSameTracks(const FrameResult& local, const msg::TrackFrame& got) {
  ASSERT_EQ(got.tracks().size(), local.tracks.size()) << "frame " << got.frame();
  for (std::size_t i = 0; i < local.tracks.size(); ++i) {
    const TrackReport& l = local.tracks[i];
    const msg::Track& g = got.tracks()[i];
    SCOPED_TRACE("frame " + std::to_string(got.frame()) + " track " + std::to_string(i));
    EXPECT_EQ(g.id(), l.id);
    EXPECT_EQ(g.class_id(), l.class_id);
    EXPECT_EQ(static_cast<int>(g.state()), static_cast<int>(l.state));
    EXPECT_EQ(g.box().x1(), l.box.x1);
    EXPECT_EQ(g.box().y1(), l.box.y1);
    EXPECT_EQ(g.box().x2(), l.box.x2);
    EXPECT_EQ(g.box().y2(), l.box.y2);
    EXPECT_EQ(g.age(), l.age);
    EXPECT_EQ(g.hits(), l.hits);
    EXPECT_EQ(g.misses(), l.misses);
    EXPECT_EQ(g.detection_index(), l.detection_index);
    EXPECT_EQ(static_cast<int>(g.stage()), static_cast<int>(l.stage));
  }
}

}  // namespace cort::testing
