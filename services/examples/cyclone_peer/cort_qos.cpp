#include "cort_qos.hpp"

#include <new>

namespace cort::cyclone_peer {

namespace {

// The policies every CORT per-frame topic shares; `keep_all` chooses the history kind (not a
// matched policy: any writer matches a KEEP_ALL reader). `instances`: the streams held at once.
void applyStreaming(dds_qos_t* qos, std::int32_t depth, bool keep_all, std::int32_t instances) {
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, keep_all ? 0 : depth);
  dds_qset_resource_limits(qos, depth * instances, instances, depth);
}

}  // namespace

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw std::bad_alloc();
}

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos::Qos(Qos&& other) noexcept : qos_(other.qos_) { other.qos_ = nullptr; }

Qos detectionsWriterQos() {
  Qos qos;
  applyStreaming(qos.get(), kDetectionsDepth, false, kMaxStreams);
  return qos;
}

Qos tracksReaderQos() {
  Qos qos;
  applyStreaming(qos.get(), kTracksDepth, true, kMaxStreams * kReaderInstancesPerStream);
  return qos;
}

}  // namespace cort::cyclone_peer
