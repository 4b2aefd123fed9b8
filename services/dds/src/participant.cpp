#include "cort/dds/participant.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "cort/dds/incompatible_qos.hpp"
#include "cort/dds/sample_refusal.hpp"
#include "cort/dds/security_profile.hpp"
#include "cort/dds/shm_permissions.hpp"

namespace cort::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {
constexpr int kMaxDomainId = 232;  // 233 and above: "port number too high"

// The files Fast DDS's load_profiles() reads (XMLProfileManager::loadDefaultXMLFile), loaded here
// first so that a bad one is an error: Fast DDS logs it and carries on with its defaults, which
// would silently put a deployment on the wrong transports. Loading a file twice is harmless:
// Fast DDS skips a file it already parsed.
std::string loadProfileFiles() {
  namespace xml = eprosima::fastrtps::xmlparser;
  std::vector<std::pair<std::string, std::string>> files;  // what names it, path
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env != nullptr && *env != '\0')
    files.emplace_back(std::string("FASTRTPS_DEFAULT_PROFILES_FILE=") + env, env);
  const char* skip = std::getenv("SKIP_DEFAULT_XML_FILE");
  if (!(skip != nullptr && skip[0] == '1') && std::ifstream("DEFAULT_FASTRTPS_PROFILES.xml"))
    files.emplace_back("DEFAULT_FASTRTPS_PROFILES.xml in the working directory", "DEFAULT_FASTRTPS_PROFILES.xml");
  for (const auto& [what, path] : files) {
    if (!std::ifstream(path)) return what + ": cannot read the Fast DDS XML profiles file";
    if (xml::XMLProfileManager::loadXMLFile(path) != xml::XMLP_ret::XML_OK)
      return what + ": Fast DDS rejects this XML profiles file (its XMLPARSER error above says where)";
  }
  fdds::DomainParticipantFactory::get_instance()->load_profiles();
  return {};
}
}  // namespace

void loadProfiles() {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [] { error = loadProfileFiles(); });
  if (!error.empty()) throw std::runtime_error(error);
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

Participant::Participant(const std::string& name, int domain_id, const std::string& security)
    : name_(name), domain_id_(resolveDomainId(domain_id)), security_(resolveSecurityDir(security)) {
  // Profiles first: the factory's default participant QoS is the default XML profile's only once
  // they are loaded (before that it is Fast DDS's built-in default, whatever the XML says).
  loadProfiles();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name_);
  const std::string subject = security_.empty() ? std::string() : applySecurityProfile(security_, qos);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos);
  if (participant_ == nullptr && !security_.empty())
    throw std::runtime_error("cannot create DDS participant '" + name_ + "' on domain " + std::to_string(domain_id_) +
                             ": Fast DDS refuses the security profile " + security_ + ": its permissions.p7s needs a grant for '" +
                             subject + "' valid now for domain " + std::to_string(domain_id_) +
                             ", and its governance.p7s a rule for that domain");
  if (participant_ == nullptr)
    throw std::runtime_error("cannot create DDS participant '" + name_ + "' on domain " + std::to_string(domain_id_));
  // Fast DDS has just created this participant's shared-memory segment and ports, readable by
  // every local user (shm_permissions.hpp).
  restrictSharedMemoryFiles();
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

void Participant::setIncompatibleQosHandler(std::function<void(const IncompatibleQos&)> handler) {
  std::lock_guard<std::mutex> lock(handler_mutex_);
  incompatible_qos_handler_ = std::move(handler);
}

void Participant::reportIncompatibleQos(const IncompatibleQos& report) {
  std::lock_guard<std::mutex> lock(handler_mutex_);
  if (incompatible_qos_handler_) {
    incompatible_qos_handler_(report);
  } else {
    std::cerr << name_ << ": warning: " << report.message() << std::endl;
  }
}

void Participant::setSampleRefusalHandler(std::function<void(const SampleRefusal&)> handler) {
  std::lock_guard<std::mutex> lock(handler_mutex_);
  sample_refusal_handler_ = std::move(handler);
}

void Participant::reportSampleRefusal(const SampleRefusal& report) {
  std::lock_guard<std::mutex> lock(handler_mutex_);
  if (sample_refusal_handler_) {
    sample_refusal_handler_(report);
  } else {
    std::cerr << name_ << ": warning: " << report.message() << std::endl;
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace cort::dds
