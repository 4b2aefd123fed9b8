#pragma once
// PingPublisher: cort-ping's publisher process. Waits for the subscriber, then publishes `count`
// cort::msg::DetectionFrame messages (`detections` boxes each) on cort/ping with the QoS of
// cort/detections, at `rate_hz`, or with rate 0 as fast as RELIABLE flow control allows (an
// acknowledgment wait every half history, as cort-replay --max-speed does).

#include <atomic>
#include <cstdint>
#include <memory>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "ping_payload.hpp"

namespace cort::tools {

struct PingPublisherOptions {
  int domain = 0;
  std::string security;  // security profile directory; empty: CORT_SECURITY, else none
  dds::Reliability reliability = dds::Reliability::Reliable;
  double rate_hz = 10.0;  // 0 = as fast as flow control allows
  std::uint64_t count = 300;
  std::uint64_t warmup = 0;  // messages sent first and not measured (pacing.hpp)
  int detections = 10;
  PingPayload payload = PingPayload::Detections;
  PingImageOptions image;  // payload Image or SharedImage
};

// Plain data.
struct PingSent {
  std::uint64_t sent = 0;
  double send_s = 0.0;  // first write to the last acknowledgment
  // Images: making each message before its write (vision::toImageMessage: a copy of the pixels,
  // or the JPEG encoding; SharedImage: the loan and the copy into it), and its data bytes.
  PingTimes prepare;
  double bytes_mean = 0.0;
};

class PingPublisher {
 public:
  explicit PingPublisher(const PingPublisherOptions& options);
  ~PingPublisher();
  // Throws std::runtime_error when the subscriber never matches or a write fails.
  void run();
  void stop() { stop_ = true; }
  const PingSent& summary() const { return summary_; }

 private:
  using DetectionsWriter = dds::Writer<msg::DetectionFrame, msg::DetectionFramePubSubType>;
  bool stopping() const;

  PingPublisherOptions options_;
  std::atomic<bool> stop_{false};
  dds::Participant participant_;
  std::unique_ptr<DetectionsWriter> writer_;
  PingSent summary_;
};

}  // namespace cort::tools
