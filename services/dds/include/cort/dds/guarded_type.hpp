#pragma once
// GuardedType<PubSubType>: the type support of every CORT topic (Participant::topic registers
// it): the generated one (fastddsgen's PubSubType), made safe for bytes from the network. It
// never throws into Fast DDS, and it refuses, instead of delivering, a sample that does not
// deserialize or does not fit its type.
//
// What Fast DDS 2.9.1 does with a received sample (src/cpp/fastdds/subscriber/history/
// DataReaderHistory.cpp, .../DataReaderImpl/ReadTakeCommand.hpp):
// - On reception, in its receive thread, the sample of a keyed topic whose writer sent no key
//   hash (Fast DDS writers send one only to readers that ask for inline QoS) gets its instance
//   from the payload: the history deserializes it into a scratch sample (ignoring the result)
//   and calls getKey on that. An exception there terminates the process; getKey returning false
//   leaves the sample in the reader's history outside every instance, where no take finds it:
//   it would hold a history slot for good.
// - On take, the sample is deserialized into the caller's; when deserialize returns false, Fast
//   DDS removes the sample from the history and the take goes on to the next one.
// So GuardedType refuses in deserialize, leaving the sample empty (T()), and getKey then gives
// the scratch sample the instance of the empty key, which no valid message has (validate()
// refuses an empty stream): the refused sample waits there until the take that removes it.
// Fast DDS passes no reason on, so the Reader that takes (topic_io.hpp) learns of each refusal
// through the RefusalSink it installs on its thread around the take; the key computation's
// refusal, on Fast DDS's thread, goes nowhere. Each refused sample is counted once, when taken.
//
// Refused: an encoding other than plain CDR (the generated code reads no other: XCDR2 or a
// parameter list would be misread), a payload fastcdr cannot read (too short, a boolean other
// than 0 or 1), a key longer than its bound (MessageKey; fixed_string would truncate it), and
// a sample whose bytes are not what its content serializes to (a bounded string truncated, a
// NUL inside one). Sizes are bounded by the payload: fastcdr refuses a sequence longer than the
// bytes left.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "cort/dds/message_keys.hpp"

namespace cort::dds {

namespace detail {

// Where GuardedType reports the samples it refuses on this thread (none when null).
struct RefusalSink {
  std::uint64_t count = 0;
  std::string reason;  // the last one's
};
inline thread_local RefusalSink* refusal_sink = nullptr;

// Why the payload is not plain CDR (encapsulation CDR_BE or CDR_LE), or "". Too short to say:
// "" (deserialization refuses it).
std::string encodingProblem(const eprosima::fastrtps::rtps::SerializedPayload_t& payload);
// Why the payload's first member, the CDR string that is every CORT message's key (`field`), is
// longer than `bound` bytes; "" when it is not, or when the payload is not plain CDR (then
// deserialization judges it). Reads only the length and the first bytes.
std::string keyLengthProblem(const eprosima::fastrtps::rtps::SerializedPayload_t& payload, const char* field,
                             std::size_t bound);
// A sample whose content serializes to `content` bytes read `read` bytes.
std::string sizeProblem(std::size_t read, std::size_t content);

// The payload size Fast DDS preallocates for each sample of a writer's or reader's history
// (TopicDataType::m_typeSize; the default memory policy, PREALLOCATED_WITH_REALLOC, never takes
// less, and grows a payload when a sample needs more): fastddsgen's maximum serialized size,
// which counts 100 elements per unbounded sequence. For the class groups' batches, whose
// elements hold sequences of their own, that is 100 x 100 elements, about 0.5 MB for every
// sample (a GroupFrame writer's 256 per stream would be 130 MB), so they preallocate what one
// frame of a batch takes at that count, as the types did when a sample was one frame.
template <class Sample>
std::uint32_t preallocatedPayload(std::uint32_t generated) {
  return generated;
}
// The sample's own fields (keys and names at their bounds) take less than this.
inline constexpr std::size_t kBatchHeaderBytes = 512;
// A batch of one Entry: its header, the sequence length and the entry at fastddsgen's count.
template <class Entry>
std::uint32_t oneEntryBatchPayload(std::uint32_t generated) {
  const std::size_t one = 4 + kBatchHeaderBytes + Entry::getMaxCdrSerializedSize(0);
  return one < generated ? static_cast<std::uint32_t>(one) : generated;
}
template <>
inline std::uint32_t preallocatedPayload<msg::GroupFrame>(std::uint32_t generated) {
  return oneEntryBatchPayload<msg::GroupFrameEntry>(generated);
}
template <>
inline std::uint32_t preallocatedPayload<msg::GroupTracks>(std::uint32_t generated) {
  return oneEntryBatchPayload<msg::GroupTracksEntry>(generated);
}

}  // namespace detail

template <class PubSubType>
class GuardedType : public PubSubType {
 public:
  using Sample = typename PubSubType::type;
  using Payload = eprosima::fastrtps::rtps::SerializedPayload_t;

  GuardedType() { this->m_typeSize = detail::preallocatedPayload<Sample>(this->m_typeSize); }

  bool serialize(void* data, Payload* payload) override {
    try {
      return PubSubType::serialize(data, payload);
    } catch (...) {
      return false;
    }
  }

  bool deserialize(Payload* payload, void* data) override {
    Sample& sample = *static_cast<Sample*>(data);
    std::string problem = refusal(*payload, sample);
    if (problem.empty()) return true;
    sample = Sample();
    if (detail::RefusalSink* sink = detail::refusal_sink) {
      ++sink->count;
      sink->reason = std::move(problem);
    }
    return false;
  }

  // Cannot throw for CORT's messages (their keys are bounded: the key buffer always holds them),
  // and would not throw into Fast DDS if it did.
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    try {
      return PubSubType::getKey(data, handle, force_md5);
    } catch (...) {
      return false;
    }
  }

  // Why `payload` is refused (see the header comment), or "" when `sample` now holds it. Does
  // what the generated deserialize does, then checks the bytes it read.
  static std::string refusal(Payload& payload, Sample& sample) {
    using Key = MessageKey<Sample>;
    if (std::string problem = detail::encodingProblem(payload); !problem.empty()) return problem;
    if constexpr (Key::bound > 0) {
      std::string problem = detail::keyLengthProblem(payload, Key::field, Key::bound);
      if (!problem.empty()) return problem;
    }
    namespace cdr = eprosima::fastcdr;
    try {
      cdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
      cdr::Cdr in(buffer, cdr::Cdr::DEFAULT_ENDIAN, cdr::Cdr::DDS_CDR);
      in.read_encapsulation();
      payload.encapsulation = in.endianness() == cdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
      sample.deserialize(in);
      // The encapsulation (4 bytes) and what the content takes: equal unless something was
      // dropped on the way in (a bounded string truncated, a string cut at a NUL).
      const std::size_t content = 4 + Sample::getCdrSerializedSize(sample);
      if (in.getSerializedDataLength() != content) return detail::sizeProblem(in.getSerializedDataLength(), content);
    } catch (const std::exception& e) {
      return std::string("does not deserialize (") + e.what() + ")";
    } catch (...) {
      return "does not deserialize";
    }
    return {};
  }
};

}  // namespace cort::dds
