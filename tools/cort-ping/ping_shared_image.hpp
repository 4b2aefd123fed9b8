#pragma once
// cort-ping --payload shared-image: the bounded, plain cort::msg::SharedImage
// (idl/cort_shared_image.idl) with Fast DDS data-sharing on (DataSharingQosPolicy ON: the reader
// reads the writer's sample pool in /dev/shm, nothing goes through a transport) or off (the same
// type over the SHM transport). The publisher loans each sample (loan_sample) and copies the
// bgr8 pixels into it, which is the whole of its "serialization"; the subscriber takes with loans
// (no copy into a sample of its own) and copies the pixels into a cv::Mat, as
// vision::fromImageMessage does for bgr8. QoS and conversions: cort/vision/shared_image.hpp.

#include <memory>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "ping_publisher.hpp"
#include "ping_subscriber.hpp"

namespace eprosima::fastdds::dds {
class DataWriter;
class DataReader;
class Publisher;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace cort::tools {

inline constexpr const char* kPingSharedImagesTopic = "cort/ping_shared_images";

class SharedImagePingPublisher {
 public:
  // Throws std::runtime_error when the writer cannot be made (data-sharing refused: the error
  // says so); run() throws std::invalid_argument for an image larger than SharedImage holds.
  explicit SharedImagePingPublisher(const PingPublisherOptions& options);
  ~SharedImagePingPublisher();
  void run();
  const PingSent& summary() const { return summary_; }

 private:
  struct Listener;
  PingPublisherOptions options_;
  dds::Participant participant_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  PingSent summary_;
};

class SharedImagePingSubscriber {
 public:
  explicit SharedImagePingSubscriber(const PingSubscriberOptions& options);
  ~SharedImagePingSubscriber();
  void run();
  const PingReceived& summary() const { return summary_; }

 private:
  PingSubscriberOptions options_;
  dds::Participant participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  PingReceived summary_;
};

}  // namespace cort::tools
