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
//
// Lazy mode (ReidMode::Lazy, docs/dds-interface.md "Lazy re-ID"): a joined frame is kept (at
// most max_pending per stream, the oldest dropped: counted in joined_dropped) and nothing is
// embedded until cort-tracker asks on cort/embedding_requests; the answer is an EmbeddingFrame
// with only the asked-for rows (detection_index). A request that comes before its frame joined
// waits (at most max_pending per stream). A request that can never be answered, because its frame
// is older than the last joined one and not held, or its indices do not fit the frame, is
// answered at once with an empty EmbeddingFrame (dimension 0: "no embeddings", the tracker goes
// on IoU-only without waiting out its timeout), counted in requests_without_frame or
// invalid_requests. A request that fails validation on its own (dds::validate) is not answered
// (counted in invalid_requests): the tracker's bounded wait covers it. Requests come in frame order, so a request for frame F drops the joined
// frames older than F (never asked for any more).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "cort/app/rate_limited_log.hpp"
#include "cort/dds/health.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/reid/embedding_selection.hpp"
#include "cort/reid/make_embedder.hpp"
#include "cortPubSubTypes.h"

namespace cort::reid {

enum class ReidMode { Eager, Lazy };

struct ReidNodeOptions {
  EmbedderOptions embedder;
  ReidMode mode = ReidMode::Eager;
  // limits.max_per_class: at most N embeddings of a class per frame (selectForEmbedding), in
  // either mode; the rows left out are counted (limited).
  ClassEmbeddingLimits limits;
  int domain = -1;
  std::string security;
  dds::Reliability image_reliability = dds::Reliability::Reliable;
  std::uint64_t max_frames = 0;  // exit after N frames embedded (tests); 0: run until stopped
  double idle_timeout_s = 0.0;   // exit S seconds after the last input, once some came; 0: never
  std::size_t max_pending = 64;
  std::size_t max_streams = dds::kDefaultMaxStreams;
  bool progress = true;
  std::ostream* log = nullptr;  // nullptr = std::cerr
  double health_period_s = 1.0;  // seconds between cort/health samples (cort/dds health.hpp); 0: none
};

struct ReidSummary {
  int domain = 0;
  std::uint64_t frames = 0, embeddings = 0;  // frames published, rows in them
  std::uint64_t unjoined = 0;                // frames dropped before their other half came
  std::uint64_t invalid_images = 0, invalid_detections = 0, refused_streams = 0, ends = 0;
  double embed_ms = 0.0;  // mean per frame: decode, crop and embed
  // Lazy mode: requests received, answered with embeddings, answered empty because their frame
  // is not here (never will be) or their indices do not fit it, and joined frames dropped unasked.
  std::uint64_t requests = 0, requests_answered = 0, requests_without_frame = 0, invalid_requests = 0;
  std::uint64_t joined_dropped = 0;
  std::uint64_t limited = 0;  // detections not embedded: over their class's limits.max_per_class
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
    // Lazy: joined frames waiting for a request, and requests waiting for their frame.
    struct Joined {
      msg::DetectionFrame detections;
      cv::Mat image;
    };
    std::map<std::int64_t, Joined> joined;
    std::map<std::int64_t, msg::EmbeddingRequest> requests;
    std::int64_t last_joined = INT64_MIN;
  };
  bool stopping() const;
  void onDetections(msg::DetectionFrame message);
  void onImage(const msg::Image& message);
  StreamState* stateOf(const std::string& stream, std::int64_t frame);
  void join(const std::string& stream, StreamState& s, std::int64_t frame);
  void onRequest(const msg::EmbeddingRequest& request);
  // cort/health's figures: frames published; dropped and lost input; invalid: images,
  // detections and requests refused, frames of streams beyond max_streams, samples refused by
  // their type. Read on the run() thread.
  dds::HealthFigures healthFigures() const;
  // Embeds `rows` of the frame (all when null) and publishes the EmbeddingFrame.
  void publish(const std::string& stream, std::int64_t frame, const msg::DetectionFrame& detections,
               const cv::Mat& image, const std::vector<std::int32_t>* rows);
  // The empty answer (dimension 0) to a request that cannot be answered.
  void publishEmpty(const std::string& stream, std::int64_t frame);
  // Answers the request for `frame` if both it and its joined frame are here.
  void answer(const std::string& stream, StreamState& s, std::int64_t frame);

  ReidNodeOptions options_;
  std::ostream& log_;
  app::RateLimitedLog warnings_;
  std::unique_ptr<Embedder> embedder_;
  dds::Participant participant_;
  std::unique_ptr<dds::HealthPublisher> health_;  // cort/health, fed by run()
  std::unique_ptr<dds::Reader<msg::DetectionFrame, msg::DetectionFramePubSubType>> detections_;
  std::unique_ptr<dds::Reader<msg::Image, msg::ImagePubSubType>> images_;
  std::unique_ptr<dds::Writer<msg::EmbeddingFrame, msg::EmbeddingFramePubSubType>> embeddings_;
  std::unique_ptr<dds::Reader<msg::EmbeddingRequest, msg::EmbeddingRequestPubSubType>> requests_;  // lazy only
  std::map<std::string, StreamState> streams_;
  ReidSummary summary_;
  double embed_ms_total_ = 0.0;
  // publish()'s per-frame scratch, kept to avoid allocating per frame: the rows it embeds, their
  // boxes, and (with limits) the candidates for selectForEmbedding and their rows.
  std::vector<std::int32_t> chosen_scratch_, where_scratch_;
  std::vector<Box> boxes_scratch_;
  std::vector<Detection> candidates_scratch_;
  std::atomic<bool> stop_{false};
};

nlohmann::json toJson(const ReidSummary& summary);

}  // namespace cort::reid
