#pragma once
// The key of each CORT message: its field and its bound (idl/cort.idl says why each bound), and
// the checks a name passes before it becomes a key.
//
// Fast DDS generates a bounded key as fixed_string<N>, which truncates a longer value on
// assignment without a word: two long stream names would silently become one stream. So every
// place that makes a key from a name that came from outside (a sequence name, --stream, a group
// name) checks it first (checkStreamName, checkProcessKey), and readers refuse a received sample
// whose key is longer than the bound (guarded_type.hpp).

#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "cort.h"

namespace cort::dds {

namespace detail {
template <class Member>
constexpr std::size_t boundOf() {
  return std::remove_cv_t<std::remove_reference_t<Member>>::max_size;
}
}  // namespace detail

// The key field of message type T (its first member in idl/cort.idl) and its bound in bytes.
// bound 0: not one of CORT's keyed messages (a test's type), whose key is not checked.
template <class T>
struct MessageKey {
  static constexpr const char* field = "key";
  static constexpr std::size_t bound = 0;
};

#define CORT_DDS_MESSAGE_KEY(Type, member)                                                     \
  template <>                                                                                 \
  struct MessageKey<msg::Type> {                                                              \
    static constexpr const char* field = #member;                                             \
    static constexpr std::size_t bound = detail::boundOf<decltype(std::declval<msg::Type&>().member())>(); \
  }
CORT_DDS_MESSAGE_KEY(DetectionFrame, stream);
CORT_DDS_MESSAGE_KEY(EmbeddingFrame, stream);
CORT_DDS_MESSAGE_KEY(EmbeddingRequest, stream);
CORT_DDS_MESSAGE_KEY(TrackFrame, stream);
CORT_DDS_MESSAGE_KEY(Image, stream);
CORT_DDS_MESSAGE_KEY(GroupFrame, stream);
CORT_DDS_MESSAGE_KEY(GroupTracks, stream);
CORT_DDS_MESSAGE_KEY(GroupState, stream);
CORT_DDS_MESSAGE_KEY(TrackerConfiguration, tracker);
CORT_DDS_MESSAGE_KEY(SolverStatus, solver_id);
CORT_DDS_MESSAGE_KEY(Health, process);
#undef CORT_DDS_MESSAGE_KEY

// The longest stream name, in bytes (80; idl/cort.idl says why).
inline constexpr std::size_t kMaxStreamName = MessageKey<msg::DetectionFrame>::bound;
static_assert(MessageKey<msg::EmbeddingFrame>::bound == kMaxStreamName &&
                  MessageKey<msg::EmbeddingRequest>::bound == kMaxStreamName &&
                  MessageKey<msg::TrackFrame>::bound == kMaxStreamName &&
                  MessageKey<msg::Image>::bound == kMaxStreamName &&
                  MessageKey<msg::GroupFrame>::bound == kMaxStreamName &&
                  MessageKey<msg::GroupTracks>::bound == kMaxStreamName &&
                  MessageKey<msg::GroupState>::bound == kMaxStreamName,
              "every stream-scoped message bounds `stream` alike");
// The longest process key: TrackerConfiguration.tracker, SolverStatus.solver_id, Health.process (255).
inline constexpr std::size_t kMaxProcessKey = MessageKey<msg::TrackerConfiguration>::bound;
static_assert(MessageKey<msg::SolverStatus>::bound == kMaxProcessKey && MessageKey<msg::Health>::bound == kMaxProcessKey,
              "process keys are bounded alike");

// Why `name` cannot be a stream name, or "" when it can: empty, longer than kMaxStreamName bytes,
// or holding a control character (bytes 0-31 and 127: stream names are printed in log lines and
// summaries). Any other byte is allowed (UTF-8 names are fine).
std::string streamNameProblem(std::string_view name);
// Throws std::invalid_argument "<what> '<name>' <problem>" when streamNameProblem says so.
void checkStreamName(std::string_view name, const std::string& what = "stream name");
// The same for a process key (`field`: "tracker", "solver_id"), bounded by kMaxProcessKey.
std::string processKeyProblem(std::string_view key);
void checkProcessKey(std::string_view key, const char* field);

// `text` fit for a log line: control characters as \xNN, at most `max` bytes of it, then
// "... (N bytes)" when it was longer.
std::string printable(std::string_view text, std::size_t max = 48);

}  // namespace cort::dds
