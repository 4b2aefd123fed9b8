#pragma once
// DetectorNode: cort-detector's process. Reads images from a FrameSource, runs a detection
// backend on each (motion, onnx, hog or cascade: detector_backend.hpp), and publishes the detections on cort/detections, one DDS stream, each frame
// with its class table, image size and stamp; an end_of_stream message once the source ends.
//
// run() waits for the subscribers, then reads, detects and publishes frame by frame, as fast as
// RELIABLE flow control allows (a folder or a file) or as the camera delivers; --rate paces a
// folder or file. stop() (any thread) or SIGINT/SIGTERM end it early; summary().interrupted
// then says so. A source that fails mid-stream (a camera that stops delivering, an image that
// vanished or does not decode, one of another size) ends the stream as its end would: the frames
// before it stay published, end_of_stream follows them, and summary().source_error names what
// failed (cort-detector then exits 1).

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/detector/frame_source.hpp"
#include "cort/detector/motion_detector.hpp"
#include "cort/detector/opencv_object_detector.hpp"
#include "cort/detector/yolo_detector.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/vision/image_message.hpp"
#include "cort/dds/health.hpp"
#include "cortPubSubTypes.h"

namespace cort::detector {

struct DetectorNodeOptions {
  std::string source;   // FrameSource's
  std::string stream;   // empty: the source's name
  ClassNames classes;   // the class table of the detections (DetectionFrame.class_names)
  std::string backend = "motion";  // motion, onnx, hog or cascade
  MotionDetectorOptions motion;
  YoloOptions onnx;
  OpenCvObjectOptions classic;      // hog and cascade (kind set from `backend`)
  double rate = 0.0;    // frames per second for a folder or file; 0: as fast as flow control allows
  bool publish_images = false;  // also publish each image on cort/images (for cort-reid)
  vision::ImageEncoding image_encoding = vision::ImageEncoding::Jpeg;
  dds::Reliability image_reliability = dds::Reliability::Reliable;
  std::int64_t max_frames = 0;  // 0: the whole source
  int domain = -1;
  std::string security;
  int wait_subscribers = 1;
  double wait_timeout_s = 10.0;
  bool progress = true;
  std::ostream* log = nullptr;  // nullptr = std::cerr
  double health_period_s = 1.0;  // seconds between cort/health samples (cort/dds health.hpp); 0: none
};

struct DetectorSummary {
  int domain = 0;
  std::string stream;
  std::uint64_t frames = 0, detections = 0;
  double seconds = 0.0, frames_per_second = 0.0;
  // Mean milliseconds per frame of each stage.
  double read_ms = 0.0, detect_ms = 0.0, publish_ms = 0.0;
  std::uint64_t images = 0;  // published on cort/images
  bool ended = false;        // end_of_stream published
  bool subscribers_matched = true;
  bool interrupted = false;
  std::string source_error;  // why the source ended early (FrameSource's message), else empty
};

class DetectorNode {
 public:
  // Opens the source and builds the backend (std::runtime_error / std::invalid_argument naming
  // what is wrong), then the participant and writer.
  explicit DetectorNode(DetectorNodeOptions options);
  ~DetectorNode();

  void run();
  void stop() { stop_ = true; }
  const DetectorSummary& summary() const { return summary_; }

 private:
  using DetectionsWriter = dds::Writer<msg::DetectionFrame, msg::DetectionFramePubSubType>;
  using ImagesWriter = dds::Writer<msg::Image, msg::ImagePubSubType>;
  bool stopping() const;
  bool waitForAcknowledgments();
  void endStream(std::int64_t last_frame);
  // cort/health: frames published (a detector refuses no input: a bad source ends its stream).
  void pollHealth(msg::HealthState state = msg::HEALTH_RUNNING);

  DetectorNodeOptions options_;
  std::ostream& log_;
  FrameSource source_;
  std::unique_ptr<DetectorBackend> backend_;
  dds::Participant participant_;
  std::unique_ptr<dds::HealthPublisher> health_;  // cort/health, fed by run()
  std::unique_ptr<DetectionsWriter> detections_;
  std::unique_ptr<ImagesWriter> images_;
  DetectorSummary summary_;
  std::atomic<bool> stop_{false};
};

nlohmann::json toJson(const DetectorSummary& summary);

}  // namespace cort::detector
