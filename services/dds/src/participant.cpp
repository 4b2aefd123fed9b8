#include "cort/dds/participant.hpp"

#include <cstdlib>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

namespace cort::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {
constexpr int kMaxDomainId = 232;  // 233 and above: "port number too high"
}

int resolveDomainId(int requested) {
  int id = requested;
  if (id < 0) {
    const char* env = std::getenv("CORT_DOMAIN_ID");
    if (env == nullptr || *env == '\0') return 0;
    char* end = nullptr;
    long value = std::strtol(env, &end, 10);
    if (*end != '\0' || value < 0 || value > kMaxDomainId)
      throw std::invalid_argument(std::string("CORT_DOMAIN_ID='") + env + "' is not a domain id in 0.." +
                                  std::to_string(kMaxDomainId));
    id = static_cast<int>(value);
  }
  if (id > kMaxDomainId)
    throw std::invalid_argument("domain id " + std::to_string(id) + " is above " + std::to_string(kMaxDomainId));
  return id;
}

Participant::Participant(const std::string& name, int domain_id)
    : name_(name), domain_id_(resolveDomainId(domain_id)) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE) reach the default QoS only once loaded: the
  // factory loads them lazily in create_participant, after this copy would have been taken.
  factory->load_profiles();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name_);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos);
  if (participant_ == nullptr)
    throw std::runtime_error("cannot create DDS participant '" + name_ + "' on domain " +
                             std::to_string(domain_id_));
}

fdds::Topic& Participant::topic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  const std::string type_name = type.get_type_name();
  auto found = topics_.find(name);
  if (found != topics_.end()) {
    if (found->second->get_type_name() != type_name)
      throw std::runtime_error("topic '" + name + "' already has type " + found->second->get_type_name() +
                               ", not " + type_name);
    return *found->second;
  }
  // Registering a type name twice is refused, so register only the first time it is seen.
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("cannot register DDS type " + type_name);
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("cannot create DDS topic '" + name + "' of type " + type_name);
  topics_.emplace(name, topic);
  return *topic;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace cort::dds
