#pragma once
// ReplayNode: cort-replay's process. Publishes recorded detection sequences on cort/detections
// (and their embeddings on cort/embeddings), one DDS stream per sequence, one sequence after
// another, paced at the recorded rate (or a given one, times a speed) or as fast as RELIABLE
// flow control allows.
//
// After each sequence it publishes an end_of_stream DetectionFrame (no detections), once the
// sequence's frames are acknowledged: the tracker ends the stream's run and forgets it, and
// recorders close the stream's file as the replay goes.
//
// run() waits for the subscribers, publishes, and waits for every RELIABLE sample to be
// acknowledged. stop() (any thread) or SIGINT/SIGTERM (cort::dds::shutdownRequested()) end it
// early; summary().interrupted then says so.

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cort/app/sequence_source.hpp"
#include "cort/app/sequence_stream.hpp"
#include "cort/dds/health.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/class_names.hpp"
#include "cortPubSubTypes.h"

namespace cort::app {
class ProgressBar;
}

namespace cort::tools {

struct ReplayNodeOptions {
  std::vector<app::SequenceInput> sequences;
  ClassNames classes;       // the class table the detections are read with (DetectionFrame.class_names)
  std::string stream;       // renames the stream of a single sequence; empty: the sequence name
  double rate = 0.0;        // frames per second; 0: the recorded rate (seqinfo frameRate, else 10)
  double speed = 1.0;       // multiple of the rate
  bool max_speed = false;   // no pacing
  dds::Reliability reliability = dds::Reliability::Reliable;
  int domain = -1;
  std::string security;     // security profile directory; empty: CORT_SECURITY, else none
  bool embeddings = false;  // publish cort/embeddings too
  int wait_subscribers = 1;  // matched readers to wait for before publishing
  double wait_timeout_s = 10.0;
  std::optional<std::pair<std::uint32_t, std::uint32_t>> image_size;  // else seqinfo, else 1242x375
  std::size_t max_streams = dds::kDefaultMaxStreams;  // the writers' instance limit
  bool progress = true;     // per-sequence lines on the log
  std::ostream* log = nullptr;  // progress and warnings; nullptr = std::cerr
  double health_period_s = 1.0;  // seconds between cort/health samples (cort/dds health.hpp); 0: none
};

struct ReplayStreamSummary {
  std::string stream;
  std::uint64_t frames = 0, detections = 0;
  double seconds = 0.0;
  double rate_hz = 0.0;  // the pace; 0 at max speed
};

struct ReplaySummary {
  int domain = 0;
  std::uint64_t frames = 0, detections = 0;
  double seconds = 0.0;  // from the first frame to the last acknowledgment
  double frames_per_second = 0.0;
  std::uint64_t ends = 0;  // end_of_stream messages published (one per sequence completed)
  bool subscribers_matched = true;  // --wait-subscribers readers matched in time
  bool interrupted = false;         // stopped before every frame was published and acknowledged
  std::vector<ReplayStreamSummary> streams;
};

class ReplayNode {
 public:
  // Creates the participant and the writers. Throws app::UsageError when --stream is given for
  // several sequences, std::runtime_error when DDS entities cannot be created.
  explicit ReplayNode(ReplayNodeOptions options);
  ~ReplayNode();
  ReplayNode(const ReplayNode&) = delete;
  ReplayNode& operator=(const ReplayNode&) = delete;

  // Throws io::ParseError for a bad sequence, std::runtime_error when a write fails.
  void run();
  void stop() { stop_ = true; }
  const ReplaySummary& summary() const { return summary_; }

 private:
  using DetectionsWriter = dds::Writer<msg::DetectionFrame, msg::DetectionFramePubSubType>;
  using EmbeddingsWriter = dds::Writer<msg::EmbeddingFrame, msg::EmbeddingFramePubSubType>;

  bool stopping() const;
  template <class W>
  bool waitForReaders(W& writer);
  bool waitForAcknowledgments();
  void publish(const app::SequenceInput& input, std::size_t index, app::ProgressBar& bar);
  // The stream's end_of_stream message, after its frames are acknowledged (RELIABLE).
  void endStream(const std::string& stream, std::int64_t last_frame);
  // cort/health: frames published so far (a replay refuses no input: a bad file is an error).
  void pollHealth(msg::HealthState state = msg::HEALTH_RUNNING);

  ReplayNodeOptions options_;
  std::ostream& log_;
  std::atomic<bool> stop_{false};
  dds::Participant participant_;
  std::unique_ptr<dds::HealthPublisher> health_;  // cort/health, fed by run()
  std::uint64_t published_ = 0;                   // frames published, over the sequences
  std::unique_ptr<DetectionsWriter> detections_;
  std::unique_ptr<EmbeddingsWriter> embeddings_;
  std::vector<std::string> class_names_ = options_.classes.names();  // DetectionFrame.class_names
  ReplaySummary summary_;
};

nlohmann::json toJson(const ReplaySummary& summary);

}  // namespace cort::tools
