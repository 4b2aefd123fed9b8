// cort-cyclone-peer: another vendor's DDS talking to CORT. Written against Eclipse Cyclone DDS's
// C API and the C types its idlc generates from idl/cort.idl, nothing of CORT's Fast DDS code:
// what a third party needs is the IDL, the topic names and compatible QoS (docs/dds-interface.md).

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <dds/version.h>

#include "cort/app/option_checks.hpp"
#include "detection_publisher.hpp"
#include "track_subscriber.hpp"

using namespace cort::cyclone_peer;

namespace {

constexpr const char* kDescription = R"(cort-cyclone-peer: a third-party Eclipse Cyclone DDS program that talks to CORT.

  subscribe  reads cort/tracks (cort::msg::TrackFrame) and writes the tracks of one stream as a
             KITTI tracking result file: the rows cort-track writes for the same input and
             configuration (the tracks the tracker marks `reported`: its output policy).
  publish    reads a KITTI-layout detection file and publishes it on cort/detections
             (cort::msg::DetectionFrame, no embeddings: cort-tracker tracks it IoU-only), after
             waiting for a matched reader, and waits for every frame to be acknowledged.

QoS as CORT's: RELIABLE, VOLATILE, keyed on `stream`; detections writer KEEP_LAST 256 per
stream, tracks reader KEEP_ALL up to 1024 per stream, 64 streams (docs/dds-interface.md).
Class names (--classes) must be the tracker's, in order: class_id indexes them.

Cyclone DDS is configured by the CYCLONEDDS_URI environment variable. On one host, with CORT's
Fast DDS processes under a UDPv4 127.0.0.1 profile with unicast discovery:
  CYCLONEDDS_URI=file://$PWD/services/examples/cyclone_peer/cyclonedds-loopback.xml
(loopback only, no multicast, well-known ports, peer 127.0.0.1, key hashes for Fast DDS 2.9;
docs/dds-interface.md explains each setting).

Domain: --domain, else the CORT_DOMAIN_ID environment variable, else 0.
Stops on SIGINT/SIGTERM (subscribe: the file is complete up to the last frame received).
Exit status: 0 on success, 1 on bad input or a DDS failure (or publish interrupted), 2 on bad
command-line options.)";

constexpr int kMaxDomainId = 232;  // RTPS ports of higher domain ids overflow 16 bits

// The node run() is executing: the signal handler only sets its atomic stop flag.
std::atomic<TrackSubscriber*> g_subscriber{nullptr};
std::atomic<DetectionPublisher*> g_publisher{nullptr};
extern "C" void onSignal(int) {
  if (TrackSubscriber* s = g_subscriber.load()) s->stop();
  if (DetectionPublisher* p = g_publisher.load()) p->stop();
}

// --domain, else $CORT_DOMAIN_ID, else 0. Throws CLI::ValidationError for a bad value.
int resolveDomain(int requested) {
  if (requested >= 0) return requested;
  const char* env = std::getenv("CORT_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long value = std::strtol(env, &end, 10);
  if (*end != '\0' || value < 0 || value > kMaxDomainId)
    throw CLI::ValidationError("CORT_DOMAIN_ID", std::string("'") + env + "' is not a domain id in 0..232");
  return static_cast<int>(value);
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::string item;
  for (char c : text + ",") {
    if (c != ',') {
      item += c;
    } else if (!item.empty()) {
      items.push_back(item);
      item.clear();
    }
  }
  return items;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-cyclone-peer"};
  app.get_formatter()->column_width(34);
  app.set_version_flag("--version", std::string("cort-cyclone-peer ") + CORT_VERSION + " (Eclipse Cyclone DDS " +
                                        DDS_VERSION + ")");
  app.require_subcommand(1);
  app.fallthrough();  // the common options may follow the mode's name
  int domain = -1;
  std::string classes;
  bool quiet = false;
  app.add_option("--domain", domain, "DDS domain id, 0..232 (default: $CORT_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, kMaxDomainId));
  app.add_option("--classes", classes, "The tracker's class names in class_id order, e.g. Car,Pedestrian,Cyclist")
      ->required();
  app.add_flag("-q,--quiet", quiet, "Only the summary line");

  TrackSubscriberOptions sub;
  CLI::App* subscribe = app.add_subcommand("subscribe", "Write cort/tracks to a KITTI result file");
  subscribe->add_option("-o,--output", sub.output, "The KITTI result file")->required();
  subscribe->add_option("--stream", sub.stream, "The stream to record (default: the first that arrives)");
  subscribe->add_option("--frames", sub.frames, "Stop after N frames (default: at the end of the stream's run)")
      ->check(cort::app::wholeNumber());
  subscribe->add_option("--idle-timeout", sub.idle_timeout_s, "Stop S seconds after the last frame; 0 = never")
      ->type_name("S")->capture_default_str()->check(cort::app::seconds());

  DetectionPublisherOptions pub;
  pub.stream = "cyclone-peer";
  bool max_speed = false;
  CLI::App* publish = app.add_subcommand("publish", "Publish a KITTI-layout detection file on cort/detections");
  publish->add_option("input", pub.input, "Detections: KITTI tracking label_02 layout, score in column 18")->required();
  publish->add_option("--stream", pub.stream, "DetectionFrame.stream")->capture_default_str();
  publish->add_option("--rate", pub.rate_hz, "Frames per second")
      ->capture_default_str()->check(cort::app::numberIn(1e-3, 1e6));
  publish->add_flag("--max-speed", max_speed, "As fast as RELIABLE flow control allows (no pacing, no loss)");
  publish->add_option("--wait-subscribers", pub.wait_subscribers, "Matched readers to wait for before publishing")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  publish->add_option("--wait-timeout", pub.wait_timeout_s, "Longest wait for them, seconds; then publish anyway")
      ->type_name("S")->capture_default_str()->check(cort::app::seconds());

  try {
    app.parse(argc, argv);
    domain = resolveDomain(domain);
    if (splitList(classes).empty()) throw CLI::ValidationError("--classes", "needs at least one class name");
    if (publish->parsed() && pub.stream.empty()) throw CLI::ValidationError("--stream", "must not be empty");
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (subscribe->parsed()) {
      sub.domain = domain;
      sub.classes = splitList(classes);
      TrackSubscriber node(sub);
      if (!quiet) std::cerr << "cort-cyclone-peer: domain " << domain << ", recording cort/tracks to " << sub.output << "\n";
      g_subscriber = &node;
      node.run();
      g_subscriber = nullptr;
      const TrackSubscriberSummary& s = node.summary();
      if (s.other_stream_frames > 0)
        std::cerr << "cort-cyclone-peer: " << s.other_stream_frames << " frames of other streams ignored\n";
      if (s.lost > 0) std::cerr << "cort-cyclone-peer: warning: " << s.lost << " cort/tracks samples lost\n";
      std::cout << "recorded " << (s.stream.empty() ? "no stream" : s.stream) << ": " << s.frames << " frames, "
                << s.rows << " rows" << (s.end_of_stream ? ", end of stream" : "") << " -> " << sub.output << std::endl;
      return 0;
    }
    pub.domain = domain;
    pub.classes = splitList(classes);
    if (max_speed) pub.rate_hz = 0.0;
    DetectionPublisher node(pub);
    if (!quiet)
      std::cerr << "cort-cyclone-peer: domain " << domain << ", publishing " << pub.input << " as stream " << pub.stream
                << " on cort/detections\n";
    g_publisher = &node;
    node.run();
    g_publisher = nullptr;
    const DetectionPublisherSummary& s = node.summary();
    std::cout << "published " << s.frames << " frames (" << s.detections << " detections) on " << pub.stream
              << (s.complete ? "" : ", interrupted before every frame was acknowledged") << std::endl;
    return s.complete ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "cort-cyclone-peer: error: " << e.what() << "\n";
    return 1;
  }
}
