#pragma once
// CORT's QoS for the two topics this peer uses, in Cyclone's C API. They repeat, policy for
// policy, what CORT's own endpoints use (services/dds/qos.cpp; docs/dds-interface.md has the
// table): a third party cannot include CORT's Fast DDS code, so it states the same numbers.
//   - RELIABLE (100 ms max blocking), VOLATILE, liveliness left at its default (AUTOMATIC,
//     infinite), as CORT offers and requests: these are the policies that decide matching.
//   - keyed on `stream`: history depth and resource limits count per stream; the writer holds 256
//     streams at once, the reader 4 x 256 (resource limits are not matched: CORT's defaults).
//   - cort/detections writer: KEEP_LAST 256 per stream, CORT's writer history.
//   - cort/tracks reader: KEEP_ALL up to 1024 frames per stream, as cort-record's: when full it
//     withholds acknowledgments instead of discarding, so a slow reader slows the tracker
//     (cort-tracker --lossless) rather than losing frames.

#include <cstdint>

#include <dds/dds.h>

namespace cort::cyclone_peer {

inline constexpr std::int32_t kDetectionsDepth = 256;  // services/dds qos.hpp kDetectionsDepth
inline constexpr std::int32_t kTracksDepth = 1024;     // kTracksDepth
inline constexpr std::int32_t kMaxStreams = 256;       // kDefaultMaxStreams
inline constexpr std::int32_t kReaderInstancesPerStream = 4;  // kReaderInstancesPerStream

// An owned dds_qos_t.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos(Qos&& other) noexcept;

  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

Qos detectionsWriterQos();
Qos tracksReaderQos();

}  // namespace cort::cyclone_peer
