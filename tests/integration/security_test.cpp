// DDS Security (deploy/security/): profiles made by deploy/security/make-security.sh into this
// test's scratch directory, a secured cort-replay -> cort-tracker -> cort-record pipeline that
// still equals cort-track byte for byte, and the participants that do not belong, none of whom
// gets a detection tracked or a track read:
//   - plain: no security at all (cort-replay, cort-track-subscriber);
//   - rogue: a complete profile of another CA (a second run of the script);
//   - no grant: a valid identity of this CA whose permissions lack the topic (the recorder
//     publishing detections, the replay subscribing tracks): Fast DDS refuses the endpoint;
//   - unchecked: a valid identity with authentication and encryption but no access-control
//     plugin, so nothing checks its own endpoints (an insider bypassing the local check): the
//     tracker refuses it, as it has no permissions to show.
// Controls show the attempts would have worked: a granted writer in this process (the replay
// identity) gets its frames tracked, and the granted viewer (cort-track-subscriber with the viewer
// profile) reads every track. Figures come from the processes' --stats JSON.
// Also: the processes' /dev/shm files are readable by their owner only, each way a profile file can
// be wrong is named, every DDS binary names a missing profile file (exit 1), and secured cort-ping
// delivers.
//
// Domains 205 (the matrix), 206 (bad profiles, every binary), 207 (cort-ping), 208 (bad profile
// files, in this process).

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <gtest/gtest.h>

#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shm_permissions.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"
#include "integration/tracker_session.hpp"

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = ChildProcess;
using DetectionsWriter = cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
using EmbeddingsWriter = cort::dds::Writer<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType>;
using TracksReader = cort::dds::Reader<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType>;

const std::string kScript = std::string(CORT_SOURCE_DIR) + "/deploy/security/make-security.sh";

// make-security.sh OUT: a CA and every role's profile.
void makeProfiles(const fs::path& out) {
  const auto r = runCommand(kScript + " " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

std::string securityArg(const fs::path& profile) { return " --security " + profile.string(); }

// Every file's content under `dir`, by relative path.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = readFile(e.path());
  return files;
}

// The /dev/shm files process `pid` has mapped (its segment, the ports it opened, semaphores),
// with their lock files (<name>_el, <name>_sl) when present.
std::set<fs::path> shmFilesOf(pid_t pid) {
  std::set<fs::path> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find("/dev/shm/");
    if (at == std::string::npos) continue;
    std::string path = line.substr(at);
    if (const auto deleted = path.find(" (deleted)"); deleted != std::string::npos) continue;
    files.insert(path);
    for (const char* lock : {"_el", "_sl"})
      if (fs::exists(path + lock)) files.insert(path + lock);
  }
  return files;
}

// Expects every one of `pid`'s /dev/shm files to be accessible by its owner only.
void expectOwnerOnlyShm(pid_t pid, const std::string& who) {
  const auto files = shmFilesOf(pid);
  EXPECT_GE(files.size(), 2u) << who << " (pid " << pid << ") maps no Fast DDS segment and port";
  for (const auto& f : files) {
    struct stat st {};
    if (::stat(f.c_str(), &st) != 0) continue;  // removed meanwhile
    EXPECT_EQ(st.st_mode & 077, 0u) << who << ": " << f << " has mode " << std::oct << (st.st_mode & 0777);
  }
}

// The lines "STREAM FRAME N_TRACKS" cort-track-subscriber printed.
std::size_t trackLines(const std::string& log) {
  static const std::regex line(R"(^\S+ -?\d+ \d+$)");
  std::istringstream in(log);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) n += std::regex_match(l, line) ? 1 : 0;
  return n;
}

// A participant with the identity of `profile` that authenticates and encrypts but runs no
// access-control plugin: nothing checks its own endpoints. Plain Fast DDS, as an attacker would
// write it; its endpoints take CORT's QoS so that only security can keep them apart.
class UncheckedParticipant {
 public:
  UncheckedParticipant(int domain, const fs::path& profile) {
    cort::dds::loadProfiles();
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
    auto& p = qos.properties().properties();
    p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + (profile / "identity_ca.pem").string());
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + (profile / "cert.pem").string());
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + (profile / "key.pem").string());
    p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos);
    cort::dds::restrictSharedMemoryFiles();
  }
  ~UncheckedParticipant() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool ok() const { return participant_ != nullptr; }

  fdds::DataWriter* detectionsWriter() {
    fdds::Topic* topic = topic_of(cort::dds::topic::kDetections, new cort::msg::DetectionFramePubSubType());
    fdds::Publisher* publisher = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    return topic && publisher ? publisher->create_datawriter(
                                    topic, cort::dds::writerQos(*publisher, topic->get_name(), cort::dds::detectionsQos()))
                              : nullptr;
  }
  fdds::DataReader* tracksReader() {
    fdds::Topic* topic = topic_of(cort::dds::topic::kTracks, new cort::msg::TrackFramePubSubType());
    fdds::Subscriber* subscriber = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    return topic && subscriber ? subscriber->create_datareader(
                                     topic, cort::dds::readerQos(*subscriber, topic->get_name(), cort::dds::tracksQos()))
                               : nullptr;
  }

 private:
  fdds::Topic* topic_of(const std::string& name, eprosima::fastdds::dds::TopicDataType* type) {
    fdds::TypeSupport support(type);
    support.register_type(participant_);
    return participant_->create_topic(name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  fdds::DomainParticipant* participant_ = nullptr;
};

// Frames of a small synthetic scene as messages of `stream`, with embeddings.
struct Outgoing {
  std::vector<cort::msg::DetectionFrame> detections;
  std::vector<cort::msg::EmbeddingFrame> embeddings;
};
Outgoing sceneMessages(const std::string& stream, int frames, std::uint32_t seed) {
  const auto scene = syntheticScene(frames, seed);
  Outgoing out;
  for (const cort::Frame& f : scene.detections.frames) {
    out.detections.push_back(cort::dds::toDetectionsMessage(f, {stream, 0, 1242, 375}));
    out.embeddings.push_back(cort::dds::toEmbeddingsMessage(f, stream, "synthetic"));
  }
  return out;
}

// The script writes a CA, every role's six files, and on a second run changes nothing.
TEST(Security, ProfileScriptMakesEveryRoleAndIsIdempotent) {
  const fs::path dir = scratchDir("security-script");
  makeProfiles(dir / "sec");
  for (const char* role : {"camera", "detector", "reid", "replay", "tracker", "solver", "recorder", "viewer", "ping", "status"})
    for (const char* file :
         {"identity_ca.pem", "cert.pem", "key.pem", "permissions_ca.pem", "governance.p7s", "permissions.p7s"}) {
      const fs::path f = dir / "sec" / role / file;
      ASSERT_TRUE(fs::is_regular_file(f)) << f;
    }
  const auto key = fs::status(dir / "sec" / "tracker" / "key.pem").permissions();
  EXPECT_EQ(key & (fs::perms::group_all | fs::perms::others_all), fs::perms::none) << "private keys are owner-only";
  const auto before = snapshot(dir / "sec");
  const auto again = runCommand(kScript + " " + (dir / "sec").string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output.find("signed"), std::string::npos) << again.output;
  EXPECT_EQ(again.output.find("issued"), std::string::npos) << again.output;
  EXPECT_TRUE(snapshot(dir / "sec") == before) << "a second run changed files";
  // Each grant names exactly its role's topics (docs/dds-interface.md), nothing else.
  const std::string recorder = readFile(dir / "sec" / "recorder" / "permissions.xml");
  EXPECT_NE(recorder.find("<subscribe>"), std::string::npos);
  // It publishes its health only.
  const auto publish = recorder.find("<publish>");
  ASSERT_NE(publish, std::string::npos) << recorder;
  EXPECT_EQ(recorder.find("<publish>", publish + 1), std::string::npos) << recorder;
  EXPECT_NE(recorder.find("<topic>cort/health</topic>", publish), std::string::npos) << recorder;
  EXPECT_NE(recorder.find("<topic>cort/tracks</topic>"), std::string::npos);
  EXPECT_EQ(recorder.find("cort/detections"), std::string::npos);
  EXPECT_NE(recorder.find("<subject_name>CN=cort-recorder,O=CORT</subject_name>"), std::string::npos) << recorder;
  // No RTPS-level protection: with it, Fast DDS 2.9.1 aborts a secured cort-tracker at full speed
  // (an assertion in add_statistics_submessage: an encoded full message leaves no room for the
  // statistics submessage; deploy/security/README.md).
  const std::string governance = readFile(dir / "sec" / "governance.xml");
  EXPECT_NE(governance.find("<rtps_protection_kind>NONE</rtps_protection_kind>"), std::string::npos) << governance;
  EXPECT_NE(governance.find("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"),
            std::string::npos);
  EXPECT_NE(governance.find("<data_protection_kind>ENCRYPT</data_protection_kind>"), std::string::npos);
  // Never into the source tree unless asked: no argument is a usage error that writes nothing.
  EXPECT_EQ(runCommand(kScript).exit_code, 2);
}

TEST(Security, SecuredPipelineEqualsCortTrackAndOutsidersGetNothing) {
  constexpr int kDomain = 205;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("security");
  makeProfiles(dir / "sec");
  makeProfiles(dir / "rogue");  // another CA
  const fs::path sec = dir / "sec", rogue = dir / "rogue";
  const auto seq = makeScene(dir / "scene", 120, 23);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  constexpr int kGrantedFrames = 20;
  const std::size_t total = seq.frames.size() + kGrantedFrames;  // what the tracker may track
  const std::string domain = domainArg(kDomain);

  // The recorder takes its profile from CORT_SECURITY (the fallback every process has).
  Child record("env CORT_SECURITY=" + (sec / "recorder").string() + " " + CORT_RECORD_BIN + " -q -o " +
                   (dir / "out").string() + " --expect-frames " + std::to_string(total) + domain +
                   statsArg(dir / "record.json"),
               dir / "record.log");
  Child viewer(std::string(CORT_SUBSCRIBER_BIN) + " --count " + std::to_string(total) + domain +
                   securityArg(sec / "viewer"),
               dir / "viewer.log");
  Child plain_reader(std::string(CORT_SUBSCRIBER_BIN) + domain, dir / "plain-reader.log");
  Child rogue_reader(std::string(CORT_SUBSCRIBER_BIN) + domain + securityArg(rogue / "viewer"), dir / "rogue-reader.log");
  // Waits for the recorder and the viewer before it subscribes to detections.
  Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 2000 --wait-subscribers 2 "
                    "--wait-timeout 30 --frames " + std::to_string(total) + domain + securityArg(sec / "tracker") +
                    statsArg(dir / "tracker.json"),
                dir / "tracker.log");

  // No grant: the replay identity may not subscribe cort/tracks; Fast DDS refuses the reader.
  const auto no_grant_reader = runCommand(std::string(CORT_SUBSCRIBER_BIN) + " --count 1" + domain +
                                          securityArg(sec / "replay"));
  EXPECT_EQ(no_grant_reader.exit_code, 1) << no_grant_reader.output;
  EXPECT_NE(no_grant_reader.output.find("cannot subscribe to cort/tracks"), std::string::npos) << no_grant_reader.output;
  {
    cort::dds::Participant replay_identity("security-no-grant-reader", kDomain, (sec / "replay").string());
    EXPECT_THROW(TracksReader(replay_identity, cort::dds::topic::kTracks, cort::dds::tracksQos()), std::runtime_error);
  }

  // The control: a granted writer (the replay identity) whose frames the tracker tracks.
  cort::dds::Participant granted("security-granted", kDomain, (sec / "replay").string());
  DetectionsWriter granted_detections(granted, cort::dds::topic::kDetections, cort::dds::detectionsQos());
  EmbeddingsWriter granted_embeddings(granted, cort::dds::topic::kEmbeddings, cort::dds::embeddingsQos());
  ASSERT_TRUE(granted_detections.waitForReaders(1, 60s)) << tracker.log() << record.log() << viewer.log();
  ASSERT_TRUE(granted_embeddings.waitForReaders(1, 30s)) << tracker.log();

  // Every process is up and matched: their shared memory is their owner's only.
  expectOwnerOnlyShm(record.pid(), "cort-record");
  expectOwnerOnlyShm(tracker.pid(), "cort-tracker");
  expectOwnerOnlyShm(viewer.pid(), "cort-track-subscriber (viewer)");
  expectOwnerOnlyShm(plain_reader.pid(), "cort-track-subscriber (plain)");
  expectOwnerOnlyShm(::getpid(), "this test");

  // Unchecked: a valid identity (the recorder's, no detections grant) without access control.
  UncheckedParticipant unchecked(kDomain, sec / "recorder");
  ASSERT_TRUE(unchecked.ok());
  fdds::DataWriter* unchecked_writer = unchecked.detectionsWriter();
  ASSERT_NE(unchecked_writer, nullptr) << "nothing checks its endpoints locally";
  UncheckedParticipant unchecked_viewer(kDomain, sec / "replay");  // the replay's: no tracks grant
  ASSERT_TRUE(unchecked_viewer.ok());
  fdds::DataReader* unchecked_reader = unchecked_viewer.tracksReader();
  ASSERT_NE(unchecked_reader, nullptr);

  // The intruders publish streams of their own while the tracker is subscribed, each waiting up
  // to 3 s for a subscriber and publishing anyway.
  struct Intruder {
    std::string name, security;
  };
  const std::vector<Intruder> intruders = {{"intruder-plain", ""},
                                           {"intruder-rogue", securityArg(rogue / "replay")},
                                           {"intruder-no-grant", securityArg(sec / "recorder")}};
  std::vector<std::unique_ptr<Child>> injections;
  for (const auto& in : intruders)
    injections.push_back(std::make_unique<Child>(
        std::string(CORT_REPLAY_BIN) + " " + scene + " --stream " + in.name + " -q --rate 200 --wait-timeout 3" +
            domain + in.security + statsArg(dir / (in.name + ".json")),
        dir / (in.name + ".log")));
  const Outgoing unchecked_frames = sceneMessages("intruder-unchecked", kGrantedFrames, 5);
  for (auto m : unchecked_frames.detections) EXPECT_TRUE(unchecked_writer->write(&m));

  const Outgoing control = sceneMessages("granted", kGrantedFrames, 7);
  for (int i = 0; i < kGrantedFrames; ++i) {
    ASSERT_TRUE(granted_embeddings.write(control.embeddings[static_cast<std::size_t>(i)]));
    ASSERT_TRUE(granted_detections.write(control.detections[static_cast<std::size_t>(i)]));
  }
  EXPECT_TRUE(granted_detections.waitForAcknowledgments(30s));

  EXPECT_EQ(injections[0]->wait(60s), 0) << injections[0]->log();  // publishes into the void
  EXPECT_EQ(injections[1]->wait(60s), 0) << injections[1]->log();
  EXPECT_EQ(injections[2]->wait(60s), 1) << injections[2]->log();  // its writer is refused
  EXPECT_NE(injections[2]->log().find("cannot create writer for cort/detections"), std::string::npos)
      << injections[2]->log();
  for (std::size_t i = 0; i < 2; ++i) {
    const auto stats = readStats(dir / (intruders[i].name + ".json"));
    EXPECT_EQ(stats.value("subscribers_matched", true), false) << intruders[i].name << ": " << stats.dump();
    EXPECT_EQ(count(stats, "frames"), seq.frames.size()) << intruders[i].name;
  }

  // The secured replay, whose stream must come out as cort-track's.
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --max-speed --wait-timeout 30" +
                                 domain + securityArg(sec / "replay"));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(viewer.wait(30s), 0) << viewer.log();

  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << record.log() << tracker.log();
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), total) << tracked.dump();
  EXPECT_EQ(count(tracked, "streams"), 2u) << "scene and granted only: " << tracked.dump();
  EXPECT_EQ(count(tracked, "invalid_frames"), 0u);
  std::set<std::string> recorded;
  for (const auto& e : fs::directory_iterator(dir / "out")) recorded.insert(e.path().filename().string());
  EXPECT_EQ(recorded, (std::set<std::string>{"granted.txt", "scene.txt"}));
  EXPECT_EQ(count(readStats(dir / "record.json"), "frames"), total);
  EXPECT_EQ(trackLines(viewer.log()), total) << "the granted viewer reads every track";

  // The readers that do not belong read nothing, and were never matched.
  EXPECT_EQ(trackLines(plain_reader.log()), 0u) << plain_reader.log();
  EXPECT_EQ(trackLines(rogue_reader.log()), 0u) << rogue_reader.log();
  cort::msg::TrackFrame sample;
  fdds::SampleInfo info;
  EXPECT_NE(unchecked_reader->take_next_sample(&sample, &info), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  fdds::SubscriptionMatchedStatus read_matches;
  unchecked_reader->get_subscription_matched_status(read_matches);
  EXPECT_EQ(read_matches.total_count, 0);
  fdds::PublicationMatchedStatus write_matches;
  unchecked_writer->get_publication_matched_status(write_matches);
  EXPECT_EQ(write_matches.total_count, 0);
}

// Each way a profile's file can be wrong is an error naming that file (checked before Fast DDS
// sees it), and a profile whose grant does not name its certificate names the subject.
TEST(Security, BadProfileFilesAreNamed) {
  constexpr int kDomain = 208;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("security-files");
  makeProfiles(dir / "sec");
  makeProfiles(dir / "rogue");
  const fs::path good = dir / "sec" / "recorder", rogue = dir / "rogue" / "recorder";
  struct Case {
    std::string name, file, replacement, message;  // replacement: a file to copy over `file`; empty: remove it
  };
  const std::vector<Case> cases = {
      {"missing key", "key.pem", "", "no such file"},
      {"garbage certificate", "cert.pem", "GARBAGE", "not a PEM certificate"},
      {"another CA's certificate", "cert.pem", (rogue / "cert.pem").string(), "not an identity of"},
      {"another identity's key", "key.pem", (rogue / "key.pem").string(), "not the private key of"},
      {"permissions signed by another CA", "permissions.p7s", (rogue / "permissions.p7s").string(), "does not verify"},
      {"governance signed by another CA", "governance.p7s", (rogue / "governance.p7s").string(), "does not verify"},
      {"tampered permissions", "permissions.p7s", "TAMPER", "does not verify"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path profile = dir / "cases" / c.file / c.name;
    fs::create_directories(profile);
    fs::copy(good, profile, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    if (c.replacement.empty()) {
      fs::remove(profile / c.file);
    } else if (c.replacement == "GARBAGE") {
      writeFile(profile / c.file, "garbage\n");
    } else if (c.replacement == "TAMPER") {
      std::string text = readFile(profile / c.file);
      text.replace(text.find("cort/tracks"), 11, "cort/tracky");
      writeFile(profile / c.file, text);
    } else {
      fs::copy_file(c.replacement, profile / c.file, fs::copy_options::overwrite_existing);
    }
    try {
      cort::dds::Participant p("security-bad-file", kDomain, profile.string());
      ADD_FAILURE() << "accepted";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find((profile / c.file).string()), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
    }
  }
  // Well-formed and signed, but the grant is another role's: Fast DDS refuses it (without saying
  // why), and the error names the certificate's subject.
  const fs::path wrong_grant = dir / "cases" / "wrong-grant";
  fs::create_directories(wrong_grant);
  fs::copy(good, wrong_grant, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  fs::copy_file(dir / "sec" / "tracker" / "permissions.p7s", wrong_grant / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  try {
    cort::dds::Participant p("security-wrong-grant", kDomain, wrong_grant.string());
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a grant for 'CN=cort-recorder,O=CORT'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cort::dds::Participant("security-no-dir", kDomain, (dir / "nowhere").string()), std::runtime_error);
}

// Every CORT DDS binary refuses a profile with a missing file, naming it, with exit status 1.
TEST(Security, EveryBinaryNamesAMissingProfileFile) {
  constexpr int kDomain = 206;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("security-bad");
  makeProfiles(dir / "sec");
  const fs::path bad = dir / "sec" / "recorder";
  fs::remove(bad / "key.pem");
  const std::string sample_input = (sample() / "detections.txt").string();
  const std::string args = domainArg(kDomain) + securityArg(bad);
  for (const std::string& command :
       {std::string(CORT_TRACKER_BIN) + " -c synthetic" + args, std::string(CORT_SOLVER_BIN) + " --group Car -c synthetic" + args,
        std::string(CORT_REPLAY_BIN) + " " + sample_input + " -c synthetic" + args,
        std::string(CORT_RECORD_BIN) + " -o " + (dir / "out").string() + args, std::string(CORT_PING_BIN) + args,
        std::string(CORT_SUBSCRIBER_BIN) + args,
        "env CORT_SECURITY=" + bad.string() + " " + CORT_RECORD_BIN + " -o " + (dir / "out").string() + domainArg(kDomain)}) {
    SCOPED_TRACE(command);
    const auto r = runCommand(command);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find((bad / "key.pem").string()), std::string::npos) << r.output;
  }
}

// cort-ping with the ping role's profile: every message arrives (encrypted).
TEST(Security, SecuredPingDelivers) {
  constexpr int kDomain = 207;
  const ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("security-ping");
  makeProfiles(dir / "sec");
  const auto r = runCommand(std::string(CORT_PING_BIN) + " --count 50 --rate 200" + domainArg(kDomain) +
                            securityArg(dir / "sec" / "ping") + statsArg(dir / "ping.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto stats = readStats(dir / "ping.json");
  EXPECT_EQ(count(stats, "received"), 50u) << stats.dump();
}

}  // namespace
