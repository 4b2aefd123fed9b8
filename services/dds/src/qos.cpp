#include "cort/dds/qos.hpp"

#include <algorithm>
#include <limits>

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

namespace cort::dds {

namespace fdds = eprosima::fastdds::dds;

std::string topic::groupFrames(const std::string& group) { return "cort/group/" + group + "/frames"; }
std::string topic::groupTracks(const std::string& group) { return "cort/group/" + group + "/tracks"; }
std::string topic::groupState(const std::string& group) { return "cort/group/" + group + "/state"; }

namespace {

fdds::ReliabilityQosPolicyKind kindOf(Reliability reliability) {
  return reliability == Reliability::Reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
}

bool isInfinite(const eprosima::fastrtps::Duration_t& d) {
  return d.seconds == TIME_T_INFINITE_SECONDS && d.nanosec == TIME_T_INFINITE_NANOSECONDS;
}

// The policies both sides share. Resource limits must be widened with the depth: Fast DDS's
// default max_samples_per_instance (400) is below KEEP_LAST 1024 and would make endpoint
// creation fail as inconsistent. `instances`: the endpoint's max_instances (qos.hpp).
template <class Qos>
void applyCommon(const EndpointQos& table, fdds::HistoryQosPolicyKind history, std::int32_t instances, Qos& qos) {
  qos.reliability().kind = kindOf(table.reliability);
  qos.durability().kind = table.durability;
  qos.history().kind = history;
  qos.history().depth = table.depth;
  qos.resource_limits().max_instances = instances;
  qos.resource_limits().max_samples_per_instance = table.depth;
  // Fast DDS refuses less (max_samples >= max_instances x max_samples_per_instance): saturate.
  qos.resource_limits().max_samples = static_cast<std::int32_t>(
      std::min<std::int64_t>(std::int64_t{table.depth} * instances, std::numeric_limits<std::int32_t>::max()));
  // Memory grows on demand; preallocating depth x streams samples of unbounded types is wasteful.
  qos.resource_limits().allocated_samples = table.depth < 100 ? table.depth : 100;
  // AUTOMATIC: the participant asserts liveliness, so a crashed process goes not-alive within
  // about one lease.
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = table.liveliness_lease;
}

// Sensor input. RELIABLE readers keep all (up to the depth per stream) instead of replacing the
// oldest: a full reader history then withholds acknowledgments, which is the back-pressure that
// lets a replay run as fast as the tracker keeps up without losing a frame (topic_io.hpp Reader).
// The history kind is not a matched (RxO) policy, so any writer still matches.
EndpointQos sensorQos(Reliability reliability) {
  EndpointQos qos;
  qos.reliability = reliability;
  qos.depth = kDetectionsDepth;
  qos.heartbeat_period_ms = kHeartbeatPeriodMs;
  if (reliability == Reliability::Reliable) qos.reader_history = fdds::KEEP_ALL_HISTORY_QOS;
  return qos;
}

}  // namespace

EndpointQos EndpointQos::withMaxStreams(std::int32_t streams) const {
  EndpointQos copy = *this;
  copy.max_streams = std::max<std::int32_t>(1, streams);
  return copy;
}

void EndpointQos::applyTo(fdds::DataWriterQos& qos) const {
  applyCommon(*this, writer_history, max_streams, qos);
  // Announce at half the lease so one lost announcement is tolerated.
  qos.liveliness().announcement_period =
      isInfinite(liveliness_lease) ? liveliness_lease
                                   : eprosima::fastrtps::Duration_t(static_cast<long double>(liveliness_lease.to_ns()) * 1e-9L / 2);
  if (heartbeat_period_ms > 0)
    qos.reliable_writer_qos().times.heartbeatPeriod =
        eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(heartbeat_period_ms) * 1000000u);
}

std::int32_t EndpointQos::readerInstances() const {
  const std::int64_t instances = std::int64_t{max_streams} * kReaderInstancesPerStream;
  return static_cast<std::int32_t>(std::min<std::int64_t>(instances, std::numeric_limits<std::int32_t>::max()));
}

void EndpointQos::applyTo(fdds::DataReaderQos& qos) const { applyCommon(*this, reader_history, readerInstances(), qos); }

bool EndpointQos::readerBackPressure() const {
  return reliability == Reliability::Reliable && reader_history == fdds::KEEP_ALL_HISTORY_QOS;
}

fdds::DataWriterQos writerQos(const fdds::Publisher& publisher, const std::string& topic, const EndpointQos& table) {
  fdds::DataWriterQos qos;
  if (publisher.get_datawriter_qos_from_profile(topic, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    qos = publisher.get_default_datawriter_qos();
  table.applyTo(qos);
  return qos;
}

fdds::DataReaderQos readerQos(const fdds::Subscriber& subscriber, const std::string& topic, const EndpointQos& table) {
  fdds::DataReaderQos qos;
  if (subscriber.get_datareader_qos_from_profile(topic, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    qos = subscriber.get_default_datareader_qos();
  table.applyTo(qos);
  return qos;
}

EndpointQos detectionsQos(Reliability reliability) { return sensorQos(reliability); }

EndpointQos embeddingsQos(Reliability reliability) { return sensorQos(reliability); }

EndpointQos embeddingRequestsQos() { return sensorQos(Reliability::Reliable); }

EndpointQos tracksQos(SlowReader slow_reader) {
  EndpointQos qos;
  qos.depth = kTracksDepth;
  qos.heartbeat_period_ms = kHeartbeatPeriodMs;
  qos.reader_history = fdds::KEEP_ALL_HISTORY_QOS;
  if (slow_reader == SlowReader::BlocksWriter) qos.writer_history = fdds::KEEP_ALL_HISTORY_QOS;
  return qos;
}

EndpointQos imagesQos(Reliability reliability) {
  EndpointQos qos;
  qos.reliability = reliability;
  qos.depth = kImagesDepth;
  // RELIABLE images (cort-detector --publish-images for cort-reid): acknowledged at the fast
  // heartbeat, as the sensor topics are; at Fast DDS's 3 s a detector waiting for them ran at
  // 0.7 frames/s.
  if (reliability == Reliability::Reliable) {
    qos.heartbeat_period_ms = kHeartbeatPeriodMs;
    qos.reader_history = fdds::KEEP_ALL_HISTORY_QOS;
  }
  return qos;
}

EndpointQos solverStatusQos() {
  EndpointQos qos;
  qos.durability = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.depth = kSolverStatusDepth;
  qos.liveliness_lease = eprosima::fastrtps::Duration_t(kSolverLeaseSeconds);
  return qos;
}

EndpointQos trackerConfigQos() {
  EndpointQos qos;
  qos.durability = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.depth = kTrackerConfigDepth;
  // The sample is written before any reader exists. A late reader gets it when both sides have
  // matched; when the writer sends it before the reader has matched the writer, it is dropped
  // and only repaired at the next heartbeat, which at Fast DDS's 3 s is often after a short-lived
  // tracker has gone (measured: a 150-frame run recorded no class names). A fast heartbeat costs
  // nothing once every reader acknowledged.
  qos.heartbeat_period_ms = kHeartbeatPeriodMs;
  return qos;
}

EndpointQos healthQos() {
  EndpointQos qos;
  qos.depth = 1;
  qos.liveliness_lease = eprosima::fastrtps::Duration_t(kHealthLeaseSeconds);
  qos.max_streams = kMaxHealthProcesses;
  return qos;
}

EndpointQos groupQos() {
  EndpointQos qos;
  qos.depth = kGroupDepth;
  qos.heartbeat_period_ms = kHeartbeatPeriodMs;
  return qos;
}

EndpointQos groupStateQos() {
  EndpointQos qos;
  qos.durability = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.depth = 1;
  qos.heartbeat_period_ms = kHeartbeatPeriodMs;
  return qos;
}

}  // namespace cort::dds
