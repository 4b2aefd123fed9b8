#pragma once
// What Fast DDS 2.9 does with a sample's bytes before CORT's listener sees it, for the message
// targets: the bytes are a serialized payload (the 4-byte encapsulation header, then CDR),
// deserialized with the type support the reader's topic registered. For a keyed type whose
// writer sent no key hash (a hostile writer need not), the reader history also deserializes the
// payload and calls getKey on the result, whether or not deserialize succeeded
// (DataReaderHistory's compute_key_for_change_fn_). deserialize returning false is a clean
// refusal; an exception from either call would escape into Fast DDS's receive thread and end the
// process, so it is let through here to end the run as a finding.

#include <cstddef>
#include <cstdint>
#include <cstring>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "cort/dds/guarded_type.hpp"
#include "cortPubSubTypes.h"
#include "expect.hpp"

namespace cort::fuzz {

// The type support CORT's readers register for each message: Participant::topic<PubSubType>
// registers GuardedType<PubSubType> (cort/dds/guarded_type.hpp) around the generated one.
template <typename Message> struct GeneratedType;
template <> struct GeneratedType<msg::DetectionFrame> { using type = msg::DetectionFramePubSubType; };
template <> struct GeneratedType<msg::EmbeddingFrame> { using type = msg::EmbeddingFramePubSubType; };
template <> struct GeneratedType<msg::EmbeddingRequest> { using type = msg::EmbeddingRequestPubSubType; };
template <> struct GeneratedType<msg::TrackFrame> { using type = msg::TrackFramePubSubType; };
template <> struct GeneratedType<msg::TrackerConfiguration> { using type = msg::TrackerConfigurationPubSubType; };
template <> struct GeneratedType<msg::GroupFrame> { using type = msg::GroupFramePubSubType; };
template <> struct GeneratedType<msg::GroupTracks> { using type = msg::GroupTracksPubSubType; };
template <> struct GeneratedType<msg::GroupState> { using type = msg::GroupStatePubSubType; };
template <> struct GeneratedType<msg::SolverStatus> { using type = msg::SolverStatusPubSubType; };
template <typename Message>
using ReaderType = dds::GuardedType<typename GeneratedType<Message>::type>;

// Deserializes `data` into `sample` with its reader's type support, as a DataReader does; false
// when the payload does not deserialize (the sample is then not delivered).
template <typename Message>
bool receive(const std::uint8_t* data, std::size_t size, Message& sample) {
  static ReaderType<Message> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  const bool deserialized = type.deserialize(&payload, &sample);
  if (type.m_isGetKeyDefined) {
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    // false would leave the sample in the history outside every instance, holding a slot for good.
    expect(type.getKey(&sample, &handle, false), "getKey gives every received sample an instance");
  }
  return deserialized;
}

}  // namespace cort::fuzz
