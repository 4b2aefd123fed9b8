#include "cort-status/health_monitor.hpp"

#include <stdexcept>
#include <utility>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <nlohmann/json.hpp>

#include "cort/dds/guarded_type.hpp"
#include "cort/dds/qos.hpp"
#include "cortPubSubTypes.h"

namespace cort::status {

namespace fdds = eprosima::fastdds::dds;

namespace {

// The writer's handle (its GUID) as the table's opaque writer id.
std::string writerKey(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  const eprosima::fastrtps::rtps::octet* bytes = handle.value;  // 16 bytes (a GUID)
  return std::string(reinterpret_cast<const char*>(bytes), 16);
}

HealthReport toReport(const msg::Health& m) {
  HealthReport r;
  r.process = m.process().to_string();
  r.program = m.program();
  r.host = m.host();
  r.state = static_cast<std::int64_t>(m.state());
  r.stamp_ns = m.stamp_ns();
  r.uptime_s = m.uptime_s();
  r.period_s = m.period_s();
  r.frames = m.frames();
  r.dropped = m.dropped();
  r.lost = m.lost();
  r.invalid = m.invalid();
  r.latency_frames = m.latency_frames();
  r.latency_p50_us = m.latency_p50_us();
  r.latency_p99_us = m.latency_p99_us();
  return r;
}

}  // namespace

HealthMonitor::HealthMonitor(dds::Participant& participant, std::size_t max_processes) : participant_(participant) {
  listener_.table = HealthTable(max_processes);
  listener_.participant = &participant_;
  fdds::Topic& topic = participant_.topic<msg::HealthPubSubType>(dds::topic::kHealth);
  subscriber_ = participant_.get().create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) throw std::runtime_error(std::string("cannot create subscriber for ") + dds::topic::kHealth);
  const auto qos = dds::healthQos().withMaxStreams(static_cast<std::int32_t>(max_processes));
  reader_ = subscriber_->create_datareader(&topic, dds::readerQos(*subscriber_, dds::topic::kHealth, qos), &listener_);
  if (reader_ == nullptr) {
    participant_.get().delete_subscriber(subscriber_);
    throw std::runtime_error(std::string("cannot create reader for ") + dds::topic::kHealth +
                             (participant_.securityProfile().empty() ? " (inconsistent QoS?)"
                                                                     : " (inconsistent QoS, or the permissions do not let it subscribe?)"));
  }
}

HealthMonitor::~HealthMonitor() {
  // The reader first: the listener must not be called once it is gone.
  subscriber_->delete_datareader(reader_);
  participant_.get().delete_subscriber(subscriber_);
}

void HealthMonitor::Listener::on_data_available(fdds::DataReader* reader) {
  fdds::SampleInfo info;
  msg::Health sample;
  dds::detail::RefusalSink refused_here;  // what GuardedType refuses in these takes
  dds::detail::RefusalSink* const outer = std::exchange(dds::detail::refusal_sink, &refused_here);
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(mutex);
    if (info.valid_data) {
      (void)table.accept(toReport(sample), writerKey(info.publication_handle), now);
    } else if (info.instance_state != fdds::ALIVE_INSTANCE_STATE) {
      table.writerGone(writerKey(info.publication_handle), /*unregistered=*/true, now);
    }
    sample = msg::Health();
  }
  dds::detail::refusal_sink = outer;
  if (refused_here.count > 0) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      table.refuse(refused_here.count, refused_here.reason);
    }
    if (auto r = refusals.add(refused_here.count, std::move(refused_here.reason), dds::topic::kHealth))
      participant->reportSampleRefusal(*r);
  }
}

void HealthMonitor::Listener::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex);
  const std::string writer = writerKey(status.last_publication_handle);
  if (status.not_alive_count_change > 0 || status.alive_count_change < 0)
    table.writerGone(writer, /*unregistered=*/false, Clock::now());
  else if (status.alive_count_change > 0)
    table.writerAlive(writer);
}

void HealthMonitor::Listener::on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& status) {
  if (status.last_reason != fdds::REJECTED_BY_INSTANCES_LIMIT) return;
  std::lock_guard<std::mutex> lock(mutex);
  table.refuse(1, std::string(dds::topic::kHealth) +
                      ": a new process's sample dropped by DDS: the reader's instance table is full "
                      "(peers hold instances they never unregister)");
}

std::string HealthMonitor::text(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(listener_.mutex);
  return formatTable(listener_.table.rows(now), listener_.table);
}

nlohmann::json HealthMonitor::json(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(listener_.mutex);
  return toJson(listener_.table.rows(now), listener_.table);
}

int HealthMonitor::matchedWriters() const {
  fdds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace cort::status
