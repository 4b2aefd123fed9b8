// Deploy-time DDS configuration (services/dds/README.md, deploy/dds/README.md): Fast DDS XML
// profiles reach CORT's participants and endpoints, and the loopback profile keeps the traffic
// on 127.0.0.1.
//
// What a process binds and maps is read from /proc while cort-ping runs (a publisher and its
// forked subscriber: a matched pair, so discovery happened): its UDP sockets (/proc/<pid>/fd ->
// socket inodes -> /proc/net/udp, udp6), its shared-memory mappings (/proc/<pid>/maps) and the
// multicast memberships of the network namespace (/proc/net/igmp).
//
// Domains 130-133 and 65-67, this file's alone.

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/run_command.hpp"

namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
using cort::testing::ChildProcess;

// The UDP part of deploy/dds/loopback.xml without its shared memory: UDPv4 on 127.0.0.1 only,
// unicast discovery. `rtps_extra` goes into the participant's <rtps>, `builtin_extra` into its
// <builtin>, `profiles_extra` after the participant (endpoint profiles).
std::string udpLoopbackProfile(const std::string& rtps_extra = "", const std::string& builtin_extra = "",
                               const std::string& profiles_extra = "") {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="udp_loopback" is_default_profile="true">
    <rtps>
      )" + rtps_extra + R"(
      <userTransports><transport_id>udp_loopback</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        )" + builtin_extra + R"(
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
  )" + profiles_extra + R"(
</profiles>
)";
}

// Socket inode -> local IPv4/IPv6 address, for every UDP socket of this network namespace.
std::map<unsigned long, std::string> udpSocketAddresses() {
  std::map<unsigned long, std::string> out;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout;
      unsigned long inode = 0;
      fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >> timeout >> inode;
      const std::string hex = local.substr(0, local.find(':'));
      char text[INET6_ADDRSTRLEN] = {};
      if (hex.size() == 8) {
        // The kernel prints the network-order address as a host-order integer.
        const in_addr addr{static_cast<in_addr_t>(std::stoul(hex, nullptr, 16))};
        inet_ntop(AF_INET, &addr, text, sizeof text);
      } else {
        in6_addr addr{};
        for (int word = 0; word < 4; ++word) {
          const auto value = static_cast<std::uint32_t>(std::stoul(hex.substr(word * 8, 8), nullptr, 16));
          std::memcpy(reinterpret_cast<char*>(&addr) + word * 4, &value, 4);
        }
        inet_ntop(AF_INET6, &addr, text, sizeof text);
      }
      out[inode] = text;
    }
  }
  return out;
}

std::set<unsigned long> socketInodes(pid_t pid) {
  std::set<unsigned long> out;
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = fs::read_symlink(fd.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) out.insert(std::stoul(target.substr(8)));
  }
  return out;
}

bool mapsFastDdsSharedMemory(pid_t pid) {
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find("/dev/shm/fastrtps_") != std::string::npos) return true;
  return false;
}

std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    // pid (comm) state ppid ...: comm may contain spaces, so read after the last ')'.
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 1));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

// Members of Fast DDS's discovery multicast group 239.255.0.1 in this network namespace, summed
// over the devices (/proc/net/igmp prints the group as a host-order integer: 0100FFEF).
int discoveryGroupMembers() {
  std::ifstream igmp("/proc/net/igmp");
  std::string line;
  int users = 0;
  while (std::getline(igmp, line)) {
    std::istringstream fields(line);
    std::string group;
    int count = 0;
    if (fields >> group >> count && group == "0100FFEF") users += count;
  }
  return users;
}

struct Observed {
  int exit_code = -1;
  std::string log;
  std::set<std::string> udp_addresses;  // every local address a cort-ping process bound
  std::size_t processes_with_sockets = 0;  // the most seen at once (publisher + subscriber: 2)
  bool shared_memory = false;             // a fastrtps_* segment mapped by either process
  int group_members_before = 0, group_members_max = 0;
};

// cort-ping (publisher + forked subscriber) with FASTRTPS_DEFAULT_PROFILES_FILE = `profile`, or
// unset when empty, sampling its processes every 20 ms until it exits.
Observed runPing(const std::string& name, const std::string& profile, int domain,
                 const std::vector<std::string>& ping_args = {"--rate", "20", "--count", "40"}) {
  const fs::path dir = cort::testing::scratchDir(name);
  std::vector<std::string> argv{"/usr/bin/env", "-u", "FASTRTPS_DEFAULT_PROFILES_FILE"};
  if (!profile.empty()) argv.push_back("FASTRTPS_DEFAULT_PROFILES_FILE=" + profile);
  argv.emplace_back(CORT_PING_BIN);
  argv.insert(argv.end(), ping_args.begin(), ping_args.end());
  argv.emplace_back("--domain");
  argv.push_back(std::to_string(domain));
  Observed seen;
  seen.group_members_before = discoveryGroupMembers();
  seen.group_members_max = seen.group_members_before;
  ChildProcess ping(argv, dir / "cort-ping.log");
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (ping.running() && std::chrono::steady_clock::now() < deadline) {
    std::vector<pid_t> pids = childrenOf(::getpid());  // cort-ping (env execs it)
    for (pid_t p : std::vector<pid_t>(pids)) {
      const auto subscriber = childrenOf(p);
      pids.insert(pids.end(), subscriber.begin(), subscriber.end());
    }
    const auto addresses = udpSocketAddresses();
    std::size_t with_sockets = 0;
    for (pid_t p : pids) {
      bool any = false;
      for (unsigned long inode : socketInodes(p)) {
        const auto it = addresses.find(inode);
        if (it == addresses.end()) continue;  // not UDP (e.g. a unix socket)
        seen.udp_addresses.insert(it->second);
        any = true;
      }
      with_sockets += any ? 1 : 0;
      seen.shared_memory = seen.shared_memory || mapsFastDdsSharedMemory(p);
    }
    seen.processes_with_sockets = std::max(seen.processes_with_sockets, with_sockets);
    seen.group_members_max = std::max(seen.group_members_max, discoveryGroupMembers());
    std::this_thread::sleep_for(20ms);
  }
  seen.exit_code = ping.wait(10s);
  seen.log = ping.log();
  return seen;
}

std::string joined(const std::set<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : " ") + s;
  return out;
}

// One test for the three runs, one after another: the multicast memberships are the network
// namespace's, so the run with Fast DDS's default transports must not overlap the others (every
// other test runs on deploy/dds/loopback.xml, which joins no group).
TEST(DdsProfile, TrafficStaysOnLoopbackUnderTheLoopbackProfiles) {
  // deploy/dds/loopback.xml: UDP on 127.0.0.1 only, no multicast; data over shared memory.
  const Observed loopback = runPing("dds-profile-loopback", CORT_DDS_TEST_PROFILE, 130);
  ASSERT_EQ(loopback.exit_code, 0) << loopback.log;
  EXPECT_EQ(loopback.processes_with_sockets, 2u) << "did not see both cort-ping processes";
  EXPECT_EQ(loopback.udp_addresses, std::set<std::string>{"127.0.0.1"}) << joined(loopback.udp_addresses);
  EXPECT_LE(loopback.group_members_max, loopback.group_members_before) << "joined 239.255.0.1";
  EXPECT_TRUE(loopback.shared_memory) << "loopback.xml carries the data over shared memory";

  // UDP-only on 127.0.0.1: the same, and no shared-memory segment at all.
  const fs::path udp_only = cort::testing::scratchDir("dds-profile-udp") / "udp-loopback.xml";
  cort::testing::writeFile(udp_only, udpLoopbackProfile());
  const Observed udp = runPing("dds-profile-udp-run", udp_only.string(), 131);
  ASSERT_EQ(udp.exit_code, 0) << udp.log;
  EXPECT_EQ(udp.processes_with_sockets, 2u);
  EXPECT_EQ(udp.udp_addresses, std::set<std::string>{"127.0.0.1"}) << joined(udp.udp_addresses);
  EXPECT_LE(udp.group_members_max, udp.group_members_before) << "joined 239.255.0.1";
  EXPECT_FALSE(udp.shared_memory) << "a UDP-only profile must create no fastrtps segment";

  // No profile, Fast DDS's default transports: UDP on every interface (0.0.0.0), multicast
  // discovery, shared memory. This is what the checks above would see if the profile were ignored.
  const Observed defaults = runPing("dds-profile-default", "", 132);
  ASSERT_EQ(defaults.exit_code, 0) << defaults.log;
  EXPECT_EQ(defaults.udp_addresses.count("0.0.0.0"), 1u) << joined(defaults.udp_addresses);
  EXPECT_GT(defaults.group_members_max, defaults.group_members_before) << "no 239.255.0.1 membership seen";
  EXPECT_TRUE(defaults.shared_memory);
}

// The profile's settings reach the participant and the endpoints, except the policies CORT's
// QoS table forces. Profiles load once per process, at the first Participant, so this must be
// the only test of this file that creates a Participant in the test process (the others run
// cort-ping); ctest runs each test in a process of its own anyway.
TEST(DdsProfile, ProfileSettingsReachParticipantAndEndpointsExceptTheForcedPolicies) {
  const fs::path profile = cort::testing::scratchDir("dds-profile-qos") / "profile.xml";
  cort::testing::writeFile(
      profile,
      udpLoopbackProfile(
          "<name>name-from-profile</name>",
          "<discovery_config><leaseDuration><sec>7</sec></leaseDuration></discovery_config>",
          // Every writer and reader: BEST_EFFORT and TRANSIENT_LOCAL (both forced by the table),
          // a lifespan and a heartbeat (not forced). cort/images writers: their own profile.
          R"(<data_writer profile_name="default_writer" is_default_profile="true">
               <qos>
                 <reliability><kind>BEST_EFFORT</kind></reliability>
                 <durability><kind>TRANSIENT_LOCAL</kind></durability>
                 <lifespan><duration><sec>11</sec></duration></lifespan>
               </qos>
               <times><heartbeatPeriod><sec>2</sec></heartbeatPeriod></times>
             </data_writer>
             <data_reader profile_name="default_reader" is_default_profile="true">
               <qos>
                 <reliability><kind>BEST_EFFORT</kind></reliability>
                 <lifespan><duration><sec>13</sec></duration></lifespan>
               </qos>
             </data_reader>
             <data_writer profile_name="cort/images">
               <qos><lifespan><duration><sec>3</sec></duration></lifespan></qos>
             </data_writer>)"));
  ASSERT_EQ(::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1), 0);

  cort::dds::Participant participant("dds_profile_test", 133);
  const fdds::DomainParticipantQos& pqos = participant.get().get_qos();
  EXPECT_EQ(pqos.name().to_string(), "dds_profile_test") << "CORT names its participants";
  EXPECT_EQ(pqos.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 7);
  EXPECT_FALSE(pqos.transport().use_builtin_transports);
  ASSERT_EQ(pqos.transport().user_transports.size(), 1u);
  const auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      pqos.transport().user_transports.front());
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});

  using DetectionsWriter = cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
  using DetectionsReader = cort::dds::Reader<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
  DetectionsReader reader(participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  DetectionsWriter writer(participant, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  const fdds::DataWriterQos wqos = writer.get().get_qos();
  EXPECT_EQ(wqos.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << "forced by the table";
  EXPECT_EQ(wqos.durability().kind, fdds::VOLATILE_DURABILITY_QOS) << "forced by the table";
  EXPECT_EQ(wqos.history().depth, cort::dds::kDetectionsDepth);
  EXPECT_EQ(wqos.reliable_writer_qos().times.heartbeatPeriod.to_ns(), cort::dds::kHeartbeatPeriodMs * 1000000LL);
  EXPECT_EQ(wqos.lifespan().duration.seconds, 11) << "not forced: the profile's";
  const fdds::DataReaderQos rqos = reader.get().get_qos();
  EXPECT_EQ(rqos.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(rqos.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(rqos.lifespan().duration.seconds, 13);
  EXPECT_TRUE(reader.backPressure());

  // The table sets no heartbeat for cort/solver_status: the profile's. cort/images writers start
  // from the profile named after their topic.
  cort::dds::Writer<cort::msg::SolverStatus, cort::msg::SolverStatusPubSubType> status(
      participant, cort::dds::topic::kSolverStatus, cort::dds::solverStatusQos());
  EXPECT_EQ(status.get().get_qos().reliable_writer_qos().times.heartbeatPeriod.seconds, 2);
  EXPECT_EQ(status.get().get_qos().durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  cort::dds::Writer<cort::msg::Image, cort::msg::ImagePubSubType> images(participant, cort::dds::topic::kImages,
                                                                          cort::dds::imagesQos());
  EXPECT_EQ(images.get().get_qos().lifespan().duration.seconds, 3);
  EXPECT_EQ(images.get().get_qos().reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);

  // Writer and reader still agree, so they match and deliver.
  ASSERT_TRUE(writer.waitForReaders(1, 10s));
  cort::msg::DetectionFrame sample;
  sample.stream("cam0");
  sample.frame(5);
  ASSERT_TRUE(writer.write(sample));
  const auto received = reader.take(10s);
  ASSERT_TRUE(received.has_value());
  EXPECT_EQ(received->frame(), 5);
}

// The segment_size of the SHM transport descriptor of a deploy/dds profile (0: none given, Fast
// DDS's 512 KiB).
std::size_t shmSegmentSize(const fs::path& profile) {
  std::ifstream in(profile);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::smatch match;
  static const std::regex shm(R"(<type>SHM</type>\s*<segment_size>([0-9]+)</segment_size>)");
  return std::regex_search(text, match, shm) ? std::stoul(match[1]) : 0;
}

// A profile with shared memory alone (as deploy/dds/shm.xml): no UDP, discovery through /dev/shm.
std::string shmOnlyProfile(std::size_t segment_size) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>shm_only</transport_id>
      <type>SHM</type>
      <segment_size>)" + std::to_string(segment_size) + R"(</segment_size>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="shm_only" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>shm_only</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
)";
}

// Raw images fit each deploy profile's shared memory: its segment holds three 1280x720 bgr8
// images (cort/images), and such images cross from one process to another with that segment
// and nothing else (no UDP to fall back on). cort-ping at full speed waits for acknowledgments
// every 2 images, so its KEEP_LAST 4 writer never replaces one unacknowledged: all arrive.
TEST(DdsProfile, Raw1280x720ImagesCrossEachDeployProfilesSharedMemoryAlone) {
  constexpr std::size_t kImageBytes = 1280 * 720 * 3;
  const fs::path deploy = fs::path(CORT_DDS_TEST_PROFILE).parent_path();
  int domain = 65;
  for (const char* name : {"loopback.xml", "shm.xml", "multihost.xml"}) {
    SCOPED_TRACE(name);
    const std::size_t segment = shmSegmentSize(deploy / name);
    EXPECT_GE(segment, 3 * kImageBytes) << "the SHM segment of deploy/dds/" << name << " is " << segment << " bytes";
    const fs::path dir = cort::testing::scratchDir(std::string("dds-profile-images-") + name);
    const fs::path profile = dir / "shm-only.xml";
    cort::testing::writeFile(profile, shmOnlyProfile(segment));
    const fs::path stats = dir / "ping.json";
    const Observed seen = runPing(std::string("dds-profile-images-run-") + name, profile.string(), domain++,
                                  {"--payload", "image", "--size", "1280x720", "--encoding", "bgr8", "--rate", "0",
                                   "--count", "8", "--stats", stats.string()});
    ASSERT_EQ(seen.exit_code, 0) << seen.log;
    EXPECT_TRUE(seen.udp_addresses.empty()) << joined(seen.udp_addresses);
    EXPECT_TRUE(seen.shared_memory);
    std::ifstream in(stats);
    const nlohmann::json json = nlohmann::json::parse(in);
    EXPECT_EQ(json.at("received"), 8) << json;
    EXPECT_EQ(json.at("image").at("bytes_mean"), double(kImageBytes)) << json;
    EXPECT_EQ(json.at("image").at("bad_images"), 0) << json;
  }
}

// A profiles file that cannot be read or that Fast DDS rejects stops the process with an error
// naming it (Fast DDS alone would log it and carry on with its default transports).
TEST(DdsProfile, ABadProfilesFileIsAnErrorNamingIt) {
  const fs::path dir = cort::testing::scratchDir("dds-profile-bad");
  const fs::path invalid = dir / "invalid.xml";
  cort::testing::writeFile(invalid, udpLoopbackProfile("<no_such_setting>1</no_such_setting>"));
  for (const fs::path& file : {dir / "missing.xml", invalid}) {
    const auto run = cort::testing::runCommand("FASTRTPS_DEFAULT_PROFILES_FILE=" + file.string() + " " +
                                               CORT_PING_BIN + " --count 1 --domain 130");
    EXPECT_EQ(run.exit_code, 1) << run.output;
    EXPECT_NE(run.output.find("FASTRTPS_DEFAULT_PROFILES_FILE=" + file.string() + ": "), std::string::npos)
        << run.output;
  }
}

}  // namespace
