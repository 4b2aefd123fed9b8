#pragma once
// One DDS domain participant per process, owned RAII-style, with the topics its endpoints share.
//
// Destroy every Writer and Reader made from a Participant before the Participant.
//
// Teardown matters: Fast DDS refuses to delete a participant that still has children
// (PRECONDITION_NOT_MET), and a participant that is never deleted leaves fastrtps_* files in
// /dev/shm. The destructor therefore deletes the contained entities first, then the participant.
//
// Deploy-time configuration: Fast DDS XML profiles (FASTRTPS_DEFAULT_PROFILES_FILE, or
// DEFAULT_FASTRTPS_PROFILES.xml in the working directory; deploy/dds/ has CORT's) are loaded
// before the first participant, and the participant starts from the default profile's QoS
// (transports, locators, discovery, buffers...). CORT sets only its name and the domain id, and
// with a security profile (security_profile.hpp) the dds.sec.* properties.
//
// Shared memory: right after creating the participant, CORT takes the group and other
// permissions off Fast DDS's /dev/shm files (shm_permissions.hpp), which Fast DDS makes 0644.

#include <functional>
#include <map>
#include <mutex>
#include <string>

#include <fastdds/dds/topic/TypeSupport.hpp>

#include "cort/dds/guarded_type.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace cort::dds {

struct IncompatibleQos;
struct SampleRefusal;

// Loads the Fast DDS XML profiles once per process (Participant's constructor calls it; a
// program that creates its participants with plain Fast DDS may call it first). Throws
// std::runtime_error naming FASTRTPS_DEFAULT_PROFILES_FILE and the file when that file cannot
// be read or Fast DDS rejects any of it (Fast DDS's own XMLPARSER error, printed above, says
// where); the same error again on every later call.
void loadProfiles();

// The domain for `requested` >= 0, else CORT_DOMAIN_ID from the environment, else 0.
// Throws std::invalid_argument for a value outside 0..232 (Fast DDS's port arithmetic
// overflows above 232).
int resolveDomainId(int requested = -1);

class Participant {
 public:
  // The default XML profile's participant QoS (Fast DDS's default: shared memory + UDPv4 on every
  // interface) with `name`. `domain_id` < 0 means resolveDomainId(); a profile's domainId is not
  // used. `security`: a security profile directory; empty means resolveSecurityDir() ($CORT_SECURITY,
  // else unsecured). Throws std::runtime_error if the profiles do not load (loadProfiles), a file
  // of the security profile is missing or bad (naming it), or the participant cannot be created.
  explicit Participant(const std::string& name, int domain_id = -1, const std::string& security = {});
  ~Participant();

  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& get() const { return *participant_; }
  int domainId() const { return domain_id_; }
  // The security profile directory it runs with; empty: unsecured.
  const std::string& securityProfile() const { return security_; }

  // The participant's topic `name` of type PubSubType, created (and the type registered) on first
  // use. Fast DDS allows one Topic object per name per participant, so a writer and a reader of
  // the same topic in one process must share it; the participant owns topics and deletes them
  // in its destructor. Throws std::runtime_error when the name is already used with another type.
  // The type registered is GuardedType<PubSubType> (guarded_type.hpp): what comes from the network
  // never throws into Fast DDS, and a sample that does not fit is refused.
  template <class PubSubType>
  eprosima::fastdds::dds::Topic& topic(const std::string& name) {
    return topic(name, eprosima::fastdds::dds::TypeSupport(new GuardedType<PubSubType>()));
  }
  eprosima::fastdds::dds::Topic& topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);
  const std::string& name() const { return name_; }

  // Where the endpoints' incompatible-QoS reports go (incompatible_qos.hpp): by default one line
  // on stderr, "<name>: warning: <report.message()>". Called on a Fast DDS thread, at most once
  // per endpoint: keep it short. Set it before creating endpoints.
  void setIncompatibleQosHandler(std::function<void(const IncompatibleQos&)> handler);
  // Called by the endpoints.
  void reportIncompatibleQos(const IncompatibleQos& report);
  // Where the readers' reports of refused samples go (sample_refusal.hpp): by default one line on
  // stderr, "<name>: warning: <report.message()>". Called on a Fast DDS thread or a reader's
  // take(), for the 1st, 2nd, 4th... refusal of each reader. Set it before creating endpoints.
  void setSampleRefusalHandler(std::function<void(const SampleRefusal&)> handler);
  void reportSampleRefusal(const SampleRefusal& report);

 private:
  std::string name_;
  int domain_id_;
  std::string security_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::mutex handler_mutex_;
  std::function<void(const IncompatibleQos&)> incompatible_qos_handler_;
  std::function<void(const SampleRefusal&)> sample_refusal_handler_;
};

}  // namespace cort::dds
