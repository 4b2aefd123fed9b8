#pragma once
// ReidNode: cort-reid's process. Subscribes cort/detections and cort/images, joins them by stream
// and frame, crops each detection, embeds it (the configured Embedder: hsv-stripes by default), and
// publishes the frame's embeddings on cort/embeddings, rows in the order of the frame's
// detections, as cort-tracker --embeddings joins them.
//
// Bounded: at most `max_pending` unjoined frames per stream on each side (the oldest go first,
// counted) and `max_streams` streams (more are refused, counted); a frame joined means the older
// unjoined ones of its stream never will be (each topic arrives in order), so they go, counted.
// An end_of_stream ends the stream: its state goes and its embeddings instance is unregistered.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "cort/app/rate_limited_log.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/reid/make_embedder.hpp"
#include "cortPubSubTypes.h"

namespace cort::reid {

struct ReidNodeOptions {
  EmbedderOptions embedder;
  int domain = -1;
  std::string security;
  dds::Reliability image_reliability = dds::Reliability::Reliable;
  std::uint64_t max_frames = 0;  // exit after N frames embedded (tests); 0: run until stopped
  double idle_timeout_s = 0.0;   // exit S seconds after the last input, once some came; 0: never
  std::size_t max_pending = 64;
  std::size_t max_streams = dds::kDefaultMaxStreams;
  bool progress = true;
  std::ostream* log = nullptr;  // nullptr = std::cerr
};

struct ReidSummary {
  int domain = 0;
  std::uint64_t frames = 0, embeddings = 0;  // frames published, rows in them
  std::uint64_t unjoined = 0;                // frames dropped before their other half came
  std::uint64_t invalid_images = 0, invalid_detections = 0, refused_streams = 0, ends = 0;
  double embed_ms = 0.0;  // mean per frame: decode, crop and embed
  bool interrupted = false;
};

class ReidNode {
 public:
  explicit ReidNode(ReidNodeOptions options);
  ~ReidNode();
  void run();
  void stop() { stop_ = true; }
  const ReidSummary& summary() const { return summary_; }

 private:
  struct StreamState {
    std::map<std::int64_t, msg::DetectionFrame> detections;
    std::map<std::int64_t, cv::Mat> images;
  };
  bool stopping() const;
  void onDetections(msg::DetectionFrame message);
  void onImage(const msg::Image& message);
  StreamState* stateOf(const std::string& stream, std::int64_t frame);
  void join(const std::string& stream, StreamState& s, std::int64_t frame);

  ReidNodeOptions options_;
  std::ostream& log_;
  app::RateLimitedLog warnings_;
  std::unique_ptr<Embedder> embedder_;
  dds::Participant participant_;
  std::unique_ptr<dds::Reader<msg::DetectionFrame, msg::DetectionFramePubSubType>> detections_;
  std::unique_ptr<dds::Reader<msg::Image, msg::ImagePubSubType>> images_;
  std::unique_ptr<dds::Writer<msg::EmbeddingFrame, msg::EmbeddingFramePubSubType>> embeddings_;
  std::map<std::string, StreamState> streams_;
  ReidSummary summary_;
  double embed_ms_total_ = 0.0;
  std::atomic<bool> stop_{false};
};

nlohmann::json toJson(const ReidSummary& summary);

}  // namespace cort::reid
