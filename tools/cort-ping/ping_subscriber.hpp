#pragma once
// PingSubscriber: cort-ping's subscriber process. Takes the cort/ping messages through the same
// listener queue as cort-tracker and cort-record and measures now - stamp_ns on the steady clock.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "ping_payload.hpp"
#include "ping_stamps.hpp"

namespace cort::tools {

// Plain data: it crosses a pipe from the subscriber process to the publisher process.
struct PingReceived {
  std::uint64_t received = 0;
  double p50_us = 0, p99_us = 0, max_us = 0, mean_us = 0;
  double arrival_fps = 0;
  // Images: turning each message taken into a cv::Mat (vision::fromImageMessage: a copy of the
  // pixels, or the JPEG decoding), and messages whose image was not the one sent.
  PingTimes consume;
  std::uint64_t bad_images = 0;
  // Detections: the hop split at the moment the reader's listener took the sample from DDS (on
  // the Fast DDS receive thread): stamp -> taken (the transport and Fast DDS) and taken -> the
  // consumer has it (the queue hand-off: a thread wake-up). latency = their sum, per message.
  PingTimes dds_hop, handoff;
};

struct PingSubscriberOptions {
  int domain = 0;
  std::string security;  // security profile directory; empty: CORT_SECURITY, else none
  dds::Reliability reliability = dds::Reliability::Reliable;
  dds::WaitMode wait_mode = dds::WaitMode::Block;
  std::uint64_t count = 0;                // stop after this many measured messages
  std::uint64_t warmup = 0;               // frames 0..warmup-1 are not measured
  std::chrono::milliseconds idle{10000};  // or this long without one
  PingPayload payload = PingPayload::Detections;
  PingImageOptions image;
  const PingStamps* stamps = nullptr;  // payload Image: the write times (the type has no stamp)
};

class PingSubscriber {
 public:
  // Creates the participant and the reader (matched from then on).
  explicit PingSubscriber(const PingSubscriberOptions& options);
  ~PingSubscriber();
  void run();
  void stop() { stop_ = true; }
  const PingReceived& summary() const { return summary_; }

 private:
  using DetectionsReader = dds::Reader<msg::DetectionFrame, msg::DetectionFramePubSubType>;
  PingSubscriberOptions options_;
  std::atomic<bool> stop_{false};
  dds::Participant participant_;
  std::unique_ptr<DetectionsReader> reader_;
  PingReceived summary_;
};

}  // namespace cort::tools
