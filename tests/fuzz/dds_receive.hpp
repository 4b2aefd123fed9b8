#pragma once
// What Fast DDS 2.9 does with a sample's bytes before CORT's listener sees it, for the message
// targets: the bytes are a serialized payload (the 4-byte encapsulation header, then CDR),
// deserialized with the generated PubSubType. For a keyed type whose writer sent no key hash
// (a hostile writer need not), the reader history also deserializes the payload and calls getKey
// on the result, whether or not deserialize succeeded (DataReaderHistory's
// compute_key_for_change_fn_). deserialize returning false is a clean refusal; an exception from
// either call would escape into Fast DDS's receive thread and end the process, so it is let
// through here to end the run as a finding.

#include <cstddef>
#include <cstdint>
#include <cstring>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "cort/dds/guarded_type.hpp"
#include "cortPubSubTypes.h"

namespace cort::fuzz {

// The type support CORT's readers register for each message (Participant::topic registers the
// generated type wrapped in dds::GuardedType for every topic): what runs on the received bytes. Change it here
// when a reader's changes.
template <typename Message> struct ReaderType;
template <> struct ReaderType<msg::DetectionFrame> { using type = dds::GuardedType<msg::DetectionFramePubSubType>; };
template <> struct ReaderType<msg::EmbeddingFrame> { using type = dds::GuardedType<msg::EmbeddingFramePubSubType>; };
template <> struct ReaderType<msg::TrackFrame> { using type = dds::GuardedType<msg::TrackFramePubSubType>; };
template <> struct ReaderType<msg::TrackerConfiguration> { using type = dds::GuardedType<msg::TrackerConfigurationPubSubType>; };
template <> struct ReaderType<msg::GroupFrame> { using type = dds::GuardedType<msg::GroupFramePubSubType>; };
template <> struct ReaderType<msg::GroupTracks> { using type = dds::GuardedType<msg::GroupTracksPubSubType>; };
template <> struct ReaderType<msg::SolverStatus> { using type = dds::GuardedType<msg::SolverStatusPubSubType>; };

// Deserializes `data` into `sample` with its reader's type support, as a DataReader does; false
// when the payload does not deserialize (the sample is then not delivered).
template <typename Message>
bool receive(const std::uint8_t* data, std::size_t size, Message& sample) {
  static typename ReaderType<Message>::type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  const bool deserialized = type.deserialize(&payload, &sample);
  if (type.m_isGetKeyDefined) {
    eprosima::fastrtps::rtps::InstanceHandle_t handle;
    (void)type.getKey(&sample, &handle, false);
  }
  return deserialized;
}

}  // namespace cort::fuzz
