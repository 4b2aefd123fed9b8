#pragma once
// DetectionPublisher: publishes a KITTI-layout detection file on cort/detections
// (cort::msg::DetectionFrame) with Cyclone DDS, one message per frame, as a camera's detector
// would: what cort-replay publishes for the same file, without embeddings (the tracker tracks
// such frames IoU-only).

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "cort/io/sequence.hpp"
#include "cyclone_entity.hpp"

namespace cort::cyclone_peer {

struct DetectionPublisherOptions {
  int domain = 0;
  std::string input;                 // KITTI tracking label_02 layout, score in column 18
  std::vector<std::string> classes;  // the class table: KITTI types -> class_id, and DetectionFrame.class_names
  std::string stream;                // DetectionFrame.stream
  double rate_hz = 10.0;             // frames per second; 0: as fast as RELIABLE flow control allows
  int wait_subscribers = 1;          // matched cort/detections readers to wait for before the first frame
  double wait_timeout_s = 10.0;
};

struct DetectionPublisherSummary {
  std::uint64_t frames = 0;
  std::uint64_t detections = 0;
  bool subscribers_matched = false;  // wait_subscribers readers were matched before publishing
  bool complete = false;             // every frame published and acknowledged (not stopped)
};

class DetectionPublisher {
 public:
  // Reads the whole file (cort::io::ParseError "FILE:LINE: ..." on bad input), joins the domain
  // and creates the writer (std::runtime_error on failure).
  explicit DetectionPublisher(DetectionPublisherOptions options);

  // Waits for the subscribers, publishes every frame and waits until every reader acknowledged
  // them (unless stopped).
  void run();
  // Async-signal-safe: run() returns within 100 ms.
  void stop() { stop_ = true; }

  const DetectionPublisherSummary& summary() const { return summary_; }

 private:
  bool waitForSubscribers();
  // True once every matched reader acknowledged everything written, false when stopped.
  bool waitForAcknowledgments();
  void publish(const Frame& frame);

  DetectionPublisherOptions options_;
  io::DetectionSequence sequence_;
  std::vector<char*> class_names_;  // DetectionFrame.class_names, pointing into options_.classes
  Entity participant_;
  Entity topic_;
  Entity writer_;
  DetectionPublisherSummary summary_;
  std::atomic<bool> stop_{false};
};

}  // namespace cort::cyclone_peer
