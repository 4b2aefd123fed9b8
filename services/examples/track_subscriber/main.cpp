// cort-track-subscriber: the smallest program that consumes CORT's tracks.
//
// It uses only the types fastddsgen generates from idl/cort.idl and the plain Fast DDS API, not
// cort_dds, to show what any other DDS application needs: the IDL, the topic name
// "cort/tracks" and a compatible QoS (services/dds/README.md). Prints one line per message:
//   STREAM FRAME N_TRACKS
// With --security DIR (or CORT_SECURITY) it joins a secured CORT domain: the nine dds.sec.*
// participant properties below are all a Fast DDS program needs (deploy/security/README.md; a
// `viewer` profile of deploy/security/make-security.sh may subscribe cort/tracks).

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "cort.h"
#include "cortPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop = true; }

// Prints from the Fast DDS thread: printing is all this program does, so there is nothing to
// hand the sample to.
struct TracksPrinter : fdds::DataReaderListener {
  void on_data_available(fdds::DataReader* reader) override {
    cort::msg::TrackFrame tracks;
    fdds::SampleInfo info;
    // --count N prints N messages, not more: samples already taken into this loop after the
    // N-th would otherwise be printed before main sees g_stop.
    while ((limit == 0 || received < limit) &&
           reader->take_next_sample(&tracks, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::cout << tracks.stream() << ' ' << tracks.frame() << ' ' << tracks.tracks().size() << std::endl;
      if (limit > 0 && ++received >= limit) g_stop = true;
    }
  }
  long limit = 0;
  std::atomic<long> received{0};
};

void usage(std::ostream& out) {
  out << "usage: cort-track-subscriber [--domain N] [--security DIR] [--count N] [--version]\n"
         "Prints 'STREAM FRAME N_TRACKS' for each message on the DDS topic cort/tracks.\n"
         "  --domain N      DDS domain id, 0..232 (default: $CORT_DOMAIN_ID or 0)\n"
         "  --security DIR  DDS Security profile directory, e.g. the viewer one of\n"
         "                  deploy/security/make-security.sh (default: $CORT_SECURITY, else none)\n"
         "  --count N       exit after N messages (default: run until SIGINT/SIGTERM)\n"
         "  --version       print the version and exit\n"
         "  --help          this text\n"
         "DDS transports and discovery: the Fast DDS XML profiles of $FASTRTPS_DEFAULT_PROFILES_FILE\n"
         "(deploy/dds/README.md).\n"
         "Exit status: 0 on success, 1 on a DDS failure, 2 on bad options.\n";
}

// DDS Security with Fast DDS's builtin plugins: the profile's six files as file:///absolute URIs.
// Fast DDS checks them when the participant is created; a missing one is named here first.
bool applySecurity(const std::string& dir, fdds::DomainParticipantQos& qos) {
  const std::filesystem::path root = std::filesystem::absolute(dir).lexically_normal();
  const std::pair<const char*, const char*> files[] = {
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", "identity_ca.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", "cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", "key.pem"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", "permissions_ca.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", "governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", "permissions.p7s"}};
  auto& properties = qos.properties().properties();
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  for (const auto& [property, name] : files) {
    const std::filesystem::path file = root / name;
    if (!std::ifstream(file)) {
      std::cerr << "cort-track-subscriber: security profile: " << file.string() << ": cannot read it\n";
      return false;
    }
    properties.emplace_back(property, "file://" + file.string());
  }
  return true;
}

// Fast DDS 2.9 makes its /dev/shm segments 0644 whatever the umask: take group and other access
// off this user's, as every CORT process does (services/dds/include/cort/dds/shm_permissions.hpp).
void restrictSharedMemoryFiles() {
  DIR* dir = opendir("/dev/shm");
  if (dir == nullptr) return;
  while (const dirent* entry = readdir(dir)) {
    struct stat st {};
    if (std::strstr(entry->d_name, "fastrtps_") == nullptr && std::strstr(entry->d_name, "fast_datasharing_") == nullptr)
      continue;
    if (fstatat(dirfd(dir), entry->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode) &&
        st.st_uid == geteuid() && (st.st_mode & (S_IRWXG | S_IRWXO)) != 0)
      fchmodat(dirfd(dir), entry->d_name, st.st_mode & S_IRWXU, 0);
  }
  closedir(dir);
}

bool parseNumber(const char* text, long max, long& value) {
  char* end = nullptr;
  value = std::strtol(text, &end, 10);
  return end != text && *end == '\0' && value >= 0 && value <= max;
}

}  // namespace

int main(int argc, char** argv) {
  long domain = 0;
  if (const char* env = std::getenv("CORT_DOMAIN_ID"); env != nullptr && *env != '\0' && !parseNumber(env, 232, domain)) {
    std::cerr << "cort-track-subscriber: CORT_DOMAIN_ID='" << env << "' is not a domain id in 0..232\n";
    return 2;
  }
  long count = 0;
  std::string security;
  if (const char* env = std::getenv("CORT_SECURITY"); env != nullptr) security = env;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      usage(std::cout);
      return 0;
    }
    if (arg == "--version") {
      std::cout << "cort-track-subscriber " << CORT_VERSION << "\n";
      return 0;
    }
    const bool takes_value = arg == "--domain" || arg == "--count" || arg == "--security";
    if (!takes_value || i + 1 >= argc) {
      std::cerr << "cort-track-subscriber: " << (takes_value ? "missing value for " : "unknown option ") << arg << "\n";
      usage(std::cerr);
      return 2;
    }
    if (arg == "--security") {
      security = argv[++i];
      continue;
    }
    long& target = arg == "--domain" ? domain : count;
    if (!parseNumber(argv[++i], arg == "--domain" ? 232 : 1000000000L, target)) {
      std::cerr << "cort-track-subscriber: bad value '" << argv[i] << "' for " << arg << "\n";
      return 2;
    }
  }

  // A clean exit deletes the participant; dying in the signal would leave /dev/shm files.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  // Deploy-time DDS configuration (deploy/dds/): Fast DDS reads FASTRTPS_DEFAULT_PROFILES_FILE
  // itself, but only logs a file it cannot parse and carries on; load it first to refuse one.
  // PARTICIPANT_QOS_DEFAULT, and the subscriber's default reader QoS below, are then the XML
  // default profile's.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (const char* profiles = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); profiles != nullptr && *profiles != '\0' &&
      factory->load_XML_profiles_file(profiles) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    std::cerr << "cort-track-subscriber: FASTRTPS_DEFAULT_PROFILES_FILE=" << profiles
              << ": cannot load this Fast DDS XML profiles file\n";
    return 1;
  }
  factory->load_profiles();
  fdds::DomainParticipantQos participant_qos = factory->get_default_participant_qos();
  if (!security.empty() && !applySecurity(security, participant_qos)) return 1;
  fdds::DomainParticipant* participant =
      factory->create_participant(static_cast<fdds::DomainId_t>(domain), participant_qos);
  if (participant == nullptr) {
    std::cerr << "cort-track-subscriber: cannot create a participant on domain " << domain
              << (security.empty() ? "" : " with the security profile " + security) << "\n";
    return 1;
  }
  restrictSharedMemoryFiles();
  int status = 0;
  TracksPrinter printer;
  printer.limit = count;
  fdds::TypeSupport type(new cort::msg::TrackFramePubSubType());
  type.register_type(participant);
  fdds::Topic* topic = participant->create_topic("cort/tracks", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* subscriber = topic ? participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT) : nullptr;

  // Compatible with CORT's writer (RELIABLE, VOLATILE, KEEP_LAST 1024). RELIABLE so that no
  // frame is lost; the resource limit must be at least the depth or creation fails. The other
  // policies are the XML profile's (DATAREADER_QOS_DEFAULT would ignore it).
  fdds::DataReaderQos qos = subscriber ? subscriber->get_default_datareader_qos() : fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = 1024;
  qos.resource_limits().max_samples_per_instance = 1024;
  qos.resource_limits().max_instances = 64;
  qos.resource_limits().max_samples = 1024 * 64;
  qos.resource_limits().allocated_samples = 100;
  fdds::DataReader* reader = subscriber ? subscriber->create_datareader(topic, qos, &printer) : nullptr;
  if (reader == nullptr) {
    std::cerr << "cort-track-subscriber: cannot subscribe to cort/tracks\n";
    status = 1;
  } else {
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  // Children first: a participant with children cannot be deleted.
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return status;
}
