#pragma once
// HealthMonitor: the cort/health reader of cort-status (QoS: cort::dds::healthQos), feeding a
// HealthTable (health_table.hpp) from Fast DDS's threads under one lock.
//
// Its own listener rather than cort::dds::Reader: a process's end is news here, and Reader
// drops it. An unregistration or disposal (a sample without data) marks the writer's process
// stopped or gone; a liveliness loss (AUTOMATIC, kHealthLeaseSeconds) marks it gone, a regained
// one alive again. Samples that do not deserialize or fit the type (guarded_type.hpp) and those
// the table refuses are counted there; the Participant reports the former as every reader does.

#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "cort-status/health_table.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/sample_refusal.hpp"

namespace eprosima::fastdds::dds {
class DataReader;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace cort::status {

class HealthMonitor {
 public:
  // Throws std::runtime_error when the reader cannot be created.
  HealthMonitor(dds::Participant& participant, std::size_t max_processes);
  ~HealthMonitor();
  HealthMonitor(const HealthMonitor&) = delete;
  HealthMonitor& operator=(const HealthMonitor&) = delete;

  // The table's rows at `now`, and the table's text or JSON, under the lock.
  std::string text(Clock::time_point now);
  nlohmann::json json(Clock::time_point now);
  int matchedWriters() const;

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
    // Samples of new processes Fast DDS dropped because the reader's instance table was full
    // (peers holding instances they never unregister): counted as refusals.
    void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                            const eprosima::fastdds::dds::SampleRejectedStatus& status) override;
    std::mutex mutex;
    HealthTable table;
    dds::detail::SampleRefusalCounter refusals;
    dds::Participant* participant = nullptr;
  };
  dds::Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace cort::status
