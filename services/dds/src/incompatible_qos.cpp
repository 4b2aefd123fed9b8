#include "cort/dds/incompatible_qos.hpp"

#include <algorithm>

namespace cort::dds {

namespace fdds = eprosima::fastdds::dds;

std::string qosPolicyName(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::USERDATA_QOS_POLICY_ID: return "USER_DATA";
    case fdds::DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case fdds::PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case fdds::DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case fdds::OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case fdds::OWNERSHIPSTRENGTH_QOS_POLICY_ID: return "OWNERSHIP_STRENGTH";
    case fdds::LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case fdds::TIMEBASEDFILTER_QOS_POLICY_ID: return "TIME_BASED_FILTER";
    case fdds::PARTITION_QOS_POLICY_ID: return "PARTITION";
    case fdds::RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case fdds::HISTORY_QOS_POLICY_ID: return "HISTORY";
    case fdds::RESOURCELIMITS_QOS_POLICY_ID: return "RESOURCE_LIMITS";
    case fdds::LIFESPAN_QOS_POLICY_ID: return "LIFESPAN";
    case fdds::DURABILITYSERVICE_QOS_POLICY_ID: return "DURABILITY_SERVICE";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    case fdds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID: return "TYPE_CONSISTENCY_ENFORCEMENT";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID: return "DISABLE_POSITIVE_ACKS";
    default: return "policy " + std::to_string(static_cast<int>(id));
  }
}

namespace {

// What usually causes the mismatch, and what to change.
std::string hintFor(const IncompatibleQos& report) {
  const std::string& policy = report.policies.empty() ? std::string() : report.policies.front();
  const bool reader = report.side == EndpointSide::Reader;
  if (policy == "RELIABILITY") {
    if (reader)
      return "a BEST_EFFORT writer cannot feed a RELIABLE reader: start this reader with --reliability "
             "best-effort (cort-tracker, cort-ping), or publish RELIABLE";
    return "a RELIABLE reader ignores a BEST_EFFORT writer: publish RELIABLE (--reliability reliable), or "
           "start the reader with --reliability best-effort (cort-tracker, cort-ping)";
  }
  if (policy == "DURABILITY")
    return "a TRANSIENT_LOCAL reader needs a TRANSIENT_LOCAL writer (services/dds/README.md lists each topic's QoS)";
  if (policy == "LIVELINESS")
    return "the writer's liveliness lease must not be longer than the reader's, nor its kind weaker";
  if (policy == "DEADLINE") return "the writer's deadline period must not be longer than the reader's";
  return "both sides must use the topic's QoS (services/dds/README.md; an XML profile may have changed it)";
}

}  // namespace

std::string IncompatibleQos::message() const {
  std::string names;
  for (const std::string& p : policies) names += (names.empty() ? "" : ", ") + p;
  if (names.empty()) names = "a policy";
  const bool reader = side == EndpointSide::Reader;
  return topic + ": this " + (reader ? "reader requests " : "writer offers ") + names +
         (reader ? " that a matched writer does not offer" : " that a matched reader does not accept") +
         ", so they exchange nothing; " + hintFor(*this) + " (later incompatible endpoints are only counted)";
}

namespace detail {

std::optional<IncompatibleQos> IncompatibleQosCounter::update(const fdds::IncompatibleQosStatus& status,
                                                             const std::string& topic, EndpointSide side) {
  count_.store(status.total_count);
  if (status.total_count == 0 || reported_.exchange(true)) return std::nullopt;
  IncompatibleQos report{topic, side, {qosPolicyName(status.last_policy_id)}};
  // Other policies of the same (first) event, in id order.
  for (const fdds::QosPolicyCount& p : status.policies) {
    const std::string name = qosPolicyName(p.policy_id);
    if (p.count > 0 && p.policy_id != status.last_policy_id &&
        std::find(report.policies.begin(), report.policies.end(), name) == report.policies.end())
      report.policies.push_back(name);
  }
  return report;
}

}  // namespace detail

}  // namespace cort::dds
