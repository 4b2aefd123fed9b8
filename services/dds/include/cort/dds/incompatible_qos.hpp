#pragma once
// Incompatible QoS: a remote writer and reader of one topic whose requested and offered QoS do
// not match (e.g. a BEST_EFFORT writer and a RELIABLE reader) never exchange a sample, and Fast
// DDS says so only through a listener callback. Every Writer and Reader (topic_io.hpp) turns the
// first such event into one IncompatibleQos report, handed to its Participant (which prints it,
// or passes it to the handler its owner set), and counts the later ones.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/core/status/IncompatibleQosStatus.hpp>

namespace cort::dds {

// "RELIABILITY", "DURABILITY", "DEADLINE", "LIVELINESS", ... (the DDS policy names);
// "policy <id>" for an id Fast DDS adds later.
std::string qosPolicyName(eprosima::fastdds::dds::QosPolicyId_t id);

enum class EndpointSide { Writer, Reader };

struct IncompatibleQos {
  std::string topic;
  EndpointSide side = EndpointSide::Reader;  // this endpoint's: a writer offers, a reader requests
  // The policies found incompatible, by name; the first is Fast DDS's last_policy_id.
  std::vector<std::string> policies;

  // One line naming the topic, the side and the policies, with a hint for the common cases,
  // e.g. "cort/detections: this reader requests RELIABILITY that a matched writer does not
  // offer, so they exchange nothing; a BEST_EFFORT writer cannot feed a RELIABLE reader: start
  // this reader with --reliability best-effort, or publish RELIABLE".
  std::string message() const;
};

namespace detail {

// What an endpoint's listener keeps: the number of incompatible remote endpoints seen, and
// whether the first was reported. Lock-free: it runs on a Fast DDS thread.
class IncompatibleQosCounter {
 public:
  // The report to hand on the first time, nothing afterwards.
  std::optional<IncompatibleQos> update(const eprosima::fastdds::dds::IncompatibleQosStatus& status,
                                        const std::string& topic, EndpointSide side);
  std::uint64_t count() const { return count_.load(); }

 private:
  std::atomic<std::uint64_t> count_{0};
  std::atomic<bool> reported_{false};
};

}  // namespace detail

}  // namespace cort::dds
