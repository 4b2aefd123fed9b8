#include "ping_shared_image.hpp"

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stamp.hpp"
#include "cort/vision/shared_image.hpp"
#include "cort_shared_imagePubSubTypes.h"
#include "ping_image.hpp"
#include "ping_pacing.hpp"

namespace cort::tools {

namespace {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

double usBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

std::string sharingName(bool on) { return on ? "data-sharing on" : "data-sharing off"; }

}  // namespace

struct SharedImagePingPublisher::Listener : fdds::DataWriterListener {
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override {
    matches.update(status.current_count);
  }
  dds::detail::MatchCounter matches;
};

SharedImagePingPublisher::SharedImagePingPublisher(const PingPublisherOptions& options)
    : options_(options), participant_("cort-ping-pub", options.domain, options.security), listener_(new Listener) {
  fdds::Topic& topic = participant_.topic<msg::SharedImagePubSubType>(kPingSharedImagesTopic);
  publisher_ = participant_.get().create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw std::runtime_error("cannot create a publisher");
  writer_ = publisher_->create_datawriter(
      &topic, vision::sharedImageWriterQos(*publisher_, kPingSharedImagesTopic, options_.reliability, options_.image.data_sharing),
      listener_.get());
  if (writer_ == nullptr)
    throw std::runtime_error(std::string("cannot create the writer of ") + kPingSharedImagesTopic + " with " +
                             sharingName(options_.image.data_sharing));
}

SharedImagePingPublisher::~SharedImagePingPublisher() {
  if (writer_ != nullptr) publisher_->delete_datawriter(writer_);
  if (publisher_ != nullptr) participant_.get().delete_publisher(publisher_);
}

void SharedImagePingPublisher::run() {
  if (!listener_->matches.waitFor(1, 20s))
    throw std::runtime_error(std::string("the subscriber never matched ") + kPingSharedImagesTopic);
  std::this_thread::sleep_for(300ms);  // matching is seen by each side separately
  const cv::Mat image = pingImage(options_.image.width, options_.image.height);
  app::LatencyHistogram prepare;
  const bool reliable = options_.reliability == dds::Reliability::Reliable;
  const auto start = Clock::now();
  summary_.sent = pacedWrites(
      options_.warmup, options_.count, options_.rate_hz, reliable, dds::kImagesDepth / 2,
      [&](std::uint64_t i) {
        const auto t0 = Clock::now();
        void* loaned = nullptr;
        // NO_LOAN_INITIALIZATION: every field is set below, the pixels by the copy.
        if (writer_->loan_sample(loaned, fdds::DataWriter::LoanInitializationKind::NO_LOAN_INITIALIZATION) !=
            ReturnCode_t::RETCODE_OK)
          throw std::runtime_error("loan_sample failed at image " + std::to_string(i));
        auto* m = static_cast<msg::SharedImage*>(loaned);
        try {
          vision::toSharedImage(image, static_cast<std::int64_t>(i), 0, *m);
        } catch (...) {
          writer_->discard_loan(loaned);
          throw;
        }
        if (i >= options_.warmup) prepare.add(usBetween(t0, Clock::now()));
        m->stamp_ns(dds::stampNs());
        if (!writer_->write(loaned)) {
          writer_->discard_loan(loaned);
          throw std::runtime_error("write failed at image " + std::to_string(i));
        }
      },
      [&] { writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)); },
      [&] { return dds::shutdownRequested(); });
  summary_.send_s = std::chrono::duration<double>(Clock::now() - start).count();
  summary_.prepare = timesOf(prepare);
  summary_.bytes_mean = static_cast<double>(image.total() * image.elemSize());
}

SharedImagePingSubscriber::SharedImagePingSubscriber(const PingSubscriberOptions& options)
    : options_(options), participant_("cort-ping-sub", options.domain, options.security) {
  fdds::Topic& topic = participant_.topic<msg::SharedImagePubSubType>(kPingSharedImagesTopic);
  subscriber_ = participant_.get().create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) throw std::runtime_error("cannot create a subscriber");
  reader_ = subscriber_->create_datareader(
      &topic, vision::sharedImageReaderQos(*subscriber_, kPingSharedImagesTopic, options_.reliability, options_.image.data_sharing));
  if (reader_ == nullptr)
    throw std::runtime_error(std::string("cannot create the reader of ") + kPingSharedImagesTopic + " with " +
                             sharingName(options_.image.data_sharing));
}

SharedImagePingSubscriber::~SharedImagePingSubscriber() {
  if (reader_ != nullptr) subscriber_->delete_datareader(reader_);
  if (subscriber_ != nullptr) participant_.get().delete_subscriber(subscriber_);
}

void SharedImagePingSubscriber::run() {
  app::LatencyHistogram latency, consume;
  Clock::time_point first, last;
  auto waited_since = Clock::now();
  PingReceived& r = summary_;
  fdds::WaitSet waitset;
  fdds::StatusCondition& condition = reader_->get_statuscondition();
  condition.set_enabled_statuses(fdds::StatusMask::data_available());
  waitset.attach_condition(condition);
  while (r.received < options_.count && !dds::shutdownRequested()) {
    fdds::LoanableSequence<msg::SharedImage> data;
    fdds::SampleInfoSeq infos;
    if (reader_->take(data, infos) != ReturnCode_t::RETCODE_OK) {
      fdds::ConditionSeq active;
      waitset.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
      if (Clock::now() - waited_since > options_.idle) break;
      continue;
    }
    const auto now = Clock::now();
    waited_since = now;
    for (fdds::LoanableCollection::size_type i = 0; i < data.length(); ++i) {
      if (!infos[i].valid_data) continue;
      const msg::SharedImage& m = data[i];
      if (m.frame() < static_cast<std::int64_t>(options_.warmup)) continue;
      latency.add(dds::latencyUs(m.stamp_ns(), now));
      const auto t0 = Clock::now();
      try {
        const cv::Mat image = vision::fromSharedImage(m);
        if (image.cols != options_.image.width || image.rows != options_.image.height) ++r.bad_images;
        // Data-sharing: the writer may have reused the sample while it was copied.
        if (!reader_->is_sample_valid(&m, &infos[i])) ++r.bad_images;
      } catch (const std::invalid_argument&) {
        ++r.bad_images;
      }
      consume.add(usBetween(t0, Clock::now()));
      if (r.received++ == 0) first = now;
      last = now;
    }
    reader_->return_loan(data, infos);
  }
  r.p50_us = latency.percentile(50);
  r.p99_us = latency.percentile(99);
  r.max_us = latency.max();
  r.mean_us = latency.mean();
  r.consume = timesOf(consume);
  r.arrival_fps = arrivalRate(r.received, first, last);
}

}  // namespace cort::tools
