#include "cort/dds/qos.hpp"

namespace cort::dds {

namespace fdds = eprosima::fastdds::dds;

std::string topic::groupFrames(const std::string& group) { return "cort/group/" + group + "/frames"; }
std::string topic::groupTracks(const std::string& group) { return "cort/group/" + group + "/tracks"; }

namespace {

fdds::ReliabilityQosPolicyKind kindOf(Reliability reliability) {
  return reliability == Reliability::Reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
}

// Applies the same policies to both sides. Resource limits must be widened with the depth:
// Fast DDS's default max_samples_per_instance (400) is below KEEP_LAST 1024 and would make
// endpoint creation fail as inconsistent.
template <class Qos>
void apply(Qos& qos, Reliability reliability, fdds::DurabilityQosPolicyKind durability, std::int32_t depth) {
  qos.reliability().kind = kindOf(reliability);
  qos.durability().kind = durability;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_instances = kMaxStreams;
  qos.resource_limits().max_samples_per_instance = depth;
  qos.resource_limits().max_samples = depth * kMaxStreams;
  // Memory grows on demand; preallocating depth x streams samples of unbounded types is wasteful.
  qos.resource_limits().allocated_samples = depth < 100 ? depth : 100;
}

EndpointQos make(Reliability reliability, fdds::DurabilityQosPolicyKind durability, std::int32_t depth) {
  EndpointQos qos{fdds::DATAWRITER_QOS_DEFAULT, fdds::DATAREADER_QOS_DEFAULT};
  apply(qos.writer, reliability, durability, depth);
  apply(qos.reader, reliability, durability, depth);
  return qos;
}

// The per-frame topics: `make` plus the short heartbeat (see kHeartbeatPeriodMs).
EndpointQos makeStreaming(Reliability reliability, std::int32_t depth) {
  EndpointQos qos = make(reliability, fdds::VOLATILE_DURABILITY_QOS, depth);
  qos.writer.reliable_writer_qos().times.heartbeatPeriod =
      eprosima::fastrtps::Duration_t(0, static_cast<std::uint32_t>(kHeartbeatPeriodMs) * 1000000u);
  return qos;
}

// Sensor input. RELIABLE readers keep all (up to the depth per stream) instead of replacing the
// oldest: a full reader history then withholds acknowledgments, which is the back-pressure that
// lets a replay run as fast as the tracker keeps up without losing a frame (topic_io.hpp Reader).
// The history kind is not a matched (RxO) policy, so any writer still matches.
EndpointQos sensorQos(Reliability reliability) {
  EndpointQos qos = makeStreaming(reliability, kDetectionsDepth);
  if (reliability == Reliability::Reliable) qos.reader.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  return qos;
}

}  // namespace

EndpointQos detectionsQos(Reliability reliability) { return sensorQos(reliability); }

EndpointQos embeddingsQos(Reliability reliability) { return sensorQos(reliability); }

EndpointQos tracksQos(SlowReader slow_reader) {
  EndpointQos qos = makeStreaming(Reliability::Reliable, kTracksDepth);
  qos.reader.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  if (slow_reader == SlowReader::BlocksWriter) qos.writer.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  return qos;
}

EndpointQos imagesQos(Reliability reliability) {
  return make(reliability, fdds::VOLATILE_DURABILITY_QOS, kImagesDepth);
}

EndpointQos solverStatusQos() {
  EndpointQos qos = make(Reliability::Reliable, fdds::TRANSIENT_LOCAL_DURABILITY_QOS, kSolverStatusDepth);
  const eprosima::fastrtps::Duration_t lease(kSolverLeaseSeconds);
  // The writer must offer a lease no longer than the reader requests, so both use the same one.
  // AUTOMATIC: the participant asserts liveliness, so a crashed solver process goes not-alive
  // within about one lease. Announce at half the lease so one lost heartbeat is tolerated.
  for (fdds::LivelinessQosPolicy* liveliness : {&qos.writer.liveliness(), &qos.reader.liveliness()}) {
    liveliness->kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    liveliness->lease_duration = lease;
  }
  qos.writer.liveliness().announcement_period = eprosima::fastrtps::Duration_t(kSolverLeaseSeconds / 2);
  return qos;
}

EndpointQos groupQos() { return makeStreaming(Reliability::Reliable, kGroupDepth); }

}  // namespace cort::dds
