#pragma once
// cort-ping --payload image: the hop of cort/images as cort-detector and cort-reid make it.
// ImagePingPublisher makes each message with vision::toImageMessage (bgr8: the pixels copied;
// jpeg: encoded), records the time (PingStamps) and writes it on cort/ping_images with
// imagesQos; ImagePingSubscriber takes it through CORT's Reader (deserialized in Fast DDS's
// listener thread, queued) and turns it back into a cv::Mat with vision::fromImageMessage. The
// hop is write -> take (serialization, transport, deserialization, the queue); making and
// reading the message are timed apart (prepare, consume).

#include <atomic>
#include <memory>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "ping_publisher.hpp"
#include "ping_stamps.hpp"
#include "ping_subscriber.hpp"

namespace cort::tools {

inline constexpr const char* kPingImagesTopic = "cort/ping_images";

class ImagePingPublisher {
 public:
  ImagePingPublisher(const PingPublisherOptions& options, PingStamps& stamps);
  ~ImagePingPublisher();
  // Throws std::runtime_error when the subscriber never matches or a write fails.
  void run();
  const PingSent& summary() const { return summary_; }

 private:
  using ImageWriter = dds::Writer<msg::Image, msg::ImagePubSubType>;
  PingPublisherOptions options_;
  PingStamps& stamps_;
  dds::Participant participant_;
  std::unique_ptr<ImageWriter> writer_;
  PingSent summary_;
};

class ImagePingSubscriber {
 public:
  explicit ImagePingSubscriber(const PingSubscriberOptions& options);
  ~ImagePingSubscriber();
  void run();
  const PingReceived& summary() const { return summary_; }

 private:
  using ImageReader = dds::Reader<msg::Image, msg::ImagePubSubType>;
  PingSubscriberOptions options_;
  dds::Participant participant_;
  std::unique_ptr<ImageReader> reader_;
  PingReceived summary_;
};

// The arrival rate of `received` messages, the first at `first` and the last at `last`.
double arrivalRate(std::uint64_t received, std::chrono::steady_clock::time_point first,
                   std::chrono::steady_clock::time_point last);

}  // namespace cort::tools
