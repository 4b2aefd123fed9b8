// cort-ping: the latency and throughput of ONE bare DDS hop on this host, with the pipeline's own
// message type, QoS and reader queue, and no tracking. It is the floor under cort-replay ->
// cort-tracker -> cort-record (two such hops plus the tracking): tools/bench-pipeline.sh reports
// both side by side, so a pipeline figure can be read against what DDS alone costs on the machine.

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/app/latency_histogram.hpp"
#include "cortPubSubTypes.h"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using DetectionsWriter = cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
using DetectionsReader = cort::dds::Reader<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;

namespace {

constexpr const char* kDescription = R"(cort-ping: one bare DDS hop, publisher process -> subscriber process.

Forks a subscriber process, then publishes --count cort::msg::DetectionFrame messages (--detections
boxes each, about 50 bytes per box) on the topic cort/ping with the QoS of cort/detections, at
--rate Hz, or with --rate 0 as fast as RELIABLE flow control allows (an acknowledgment wait every
half history, as cort-replay --max-speed does). The subscriber takes them through the same
listener queue as cort-tracker and cort-record and measures now - stamp_ns on the steady clock.

Prints one line: messages received/sent, p50/p99/max latency in microseconds and the arrival
rate, and with --json writes them to a file. Nothing is tracked: this is what DDS alone costs
between two processes on this host, the floor of the tracking pipeline (two hops).

Domain: --domain, else CORT_DOMAIN_ID, else 0. Exit status: 0 when every message arrived,
1 on a DDS failure or a lost message, 2 on bad options.)";

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

struct HopResult {
  std::uint64_t received = 0;
  double p50 = 0, p99 = 0, max = 0, mean = 0, arrival_fps = 0;
};

// The subscriber (child process): takes `count` messages, or stops after `idle` without one.
HopResult subscribe(int domain, cort::dds::Reliability reliability, cort::dds::WaitMode wait_mode, std::uint64_t count,
                    std::chrono::seconds idle, int ready_fd) {
  cort::dds::Participant participant("cort-ping-sub", domain);
  DetectionsReader reader(participant, "cort/ping", cort::dds::detectionsQos(reliability), 1u << 16);
  reader.setWaitMode(wait_mode);
  const char ok = 1;
  if (::write(ready_fd, &ok, 1) != 1) return {};
  ::close(ready_fd);
  cort::app::LatencyHistogram latency;
  Clock::time_point first, last;
  HopResult r;
  auto waited_since = Clock::now();
  while (r.received < count && !cort::dds::shutdownRequested()) {
    auto m = reader.take(100ms);
    const auto now = Clock::now();
    if (!m) {
      if (now - waited_since > idle) break;
      continue;
    }
    waited_since = now;
    latency.add(static_cast<double>(nowNs() - m->stamp_ns()) / 1000.0);
    if (r.received++ == 0) first = now;
    last = now;
  }
  r.p50 = latency.percentile(50);
  r.p99 = latency.percentile(99);
  r.max = latency.max();
  r.mean = latency.mean();
  const double span = std::chrono::duration<double>(last - first).count();
  r.arrival_fps = r.received > 1 && span > 0 ? static_cast<double>(r.received - 1) / span : 0.0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-ping"};
  app.get_formatter()->column_width(30);
  double rate = 10.0;
  std::uint64_t count = 300;
  int detections = 10, domain = -1;
  std::string reliability = "reliable", json_path;
  bool busy_poll = false;
  app.add_option("--rate", rate, "Messages per second; 0 = as fast as flow control allows")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--count", count, "Messages to send")->capture_default_str()->check(CLI::Range(1, 10000000));
  app.add_option("--detections", detections, "Boxes per message")->capture_default_str()->check(CLI::Range(0, 100000));
  app.add_option("--reliability", reliability, "reliable or best-effort")
      ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: $CORT_DOMAIN_ID, else 0)");
  app.add_option("--json", json_path, "Write the figures to this JSON file");
  app.add_flag("--busy-poll", busy_poll, "The subscriber polls instead of sleeping (as cort-tracker --busy-poll)");
  try {
    app.parse(argc, argv);
    domain = cort::dds::resolveDomainId(domain);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "cort-ping: error: " << e.what() << "\n";
    return 2;
  }
  const auto rel = reliability == "reliable" ? cort::dds::Reliability::Reliable : cort::dds::Reliability::BestEffort;

  // Fork before any DDS entity exists: Fast DDS threads do not survive a fork.
  int ready[2], result[2];
  if (::pipe(ready) != 0 || ::pipe(result) != 0) {
    std::cerr << "cort-ping: error: pipe: " << std::strerror(errno) << "\n";
    return 1;
  }
  cort::dds::installShutdownHandlers();
  const pid_t child = ::fork();
  if (child < 0) {
    std::cerr << "cort-ping: error: fork: " << std::strerror(errno) << "\n";
    return 1;
  }
  if (child == 0) {
    ::close(ready[0]);
    ::close(result[0]);
    int code = 0;
    try {
      const HopResult r = subscribe(domain, rel, busy_poll ? cort::dds::WaitMode::Spin : cort::dds::WaitMode::Block,
                                    count, 10s, ready[1]);
      if (::write(result[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) code = 1;
    } catch (const std::exception& e) {
      std::cerr << "cort-ping (subscriber): error: " << e.what() << "\n";
      code = 1;
    }
    ::close(result[1]);
    std::_Exit(code);  // skip the parent's static destructors (none are DDS's in this process)
  }
  ::close(ready[1]);
  ::close(result[1]);

  int code = 0;
  HopResult r;
  double send_s = 0;
  try {
    char byte = 0;
    if (::read(ready[0], &byte, 1) != 1) throw std::runtime_error("the subscriber process failed to start");
    cort::dds::Participant participant("cort-ping-pub", domain);
    DetectionsWriter writer(participant, "cort/ping", cort::dds::detectionsQos(rel));
    if (!writer.waitForReaders(1, 20s)) throw std::runtime_error("the subscriber never matched cort/ping");
    std::this_thread::sleep_for(300ms);  // matching is seen by each side separately
    cort::msg::DetectionFrame m;
    m.stream("ping");
    m.width(1242);
    m.height(375);
    m.detections().resize(static_cast<std::size_t>(detections));
    for (int i = 0; i < detections; ++i) {
      auto& d = m.detections()[static_cast<std::size_t>(i)];
      d.class_id(i % 3);
      d.score(0.9f);
      d.box().x1(10.0 * i);
      d.box().y1(20.0);
      d.box().x2(10.0 * i + 40.0);
      d.box().y2(120.0);
    }
    const auto period = rate > 0 ? std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate))
                                 : Clock::duration::zero();
    constexpr std::uint64_t kAckEvery = cort::dds::kDetectionsDepth / 2;
    const auto start = Clock::now();
    auto next = start;
    for (std::uint64_t i = 0; i < count && !cort::dds::shutdownRequested(); ++i) {
      if (rate > 0) {
        std::this_thread::sleep_until(next);
        next += period;
      } else if (rel == cort::dds::Reliability::Reliable && i > 0 && i % kAckEvery == 0) {
        writer.waitForAcknowledgments(10s);
      }
      m.frame(static_cast<std::int64_t>(i));
      m.stamp_ns(nowNs());
      if (!writer.write(m)) throw std::runtime_error("write failed at message " + std::to_string(i));
    }
    if (rel == cort::dds::Reliability::Reliable) writer.waitForAcknowledgments(10s);
    send_s = std::chrono::duration<double>(Clock::now() - start).count();
  } catch (const std::exception& e) {
    std::cerr << "cort-ping: error: " << e.what() << "\n";
    code = 1;
    ::kill(child, SIGTERM);
  }
  if (::read(result[0], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) code = 1;
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) code = 1;
  if (code != 0 && r.received == 0) return 1;

  char pace[32] = "max speed";
  if (rate > 0) std::snprintf(pace, sizeof pace, "%g Hz", rate);
  std::printf("cort-ping: %llu/%llu messages, %d boxes, %s: latency us p50 %.1f p99 %.1f max %.1f; %.0f messages/s\n",
              static_cast<unsigned long long>(r.received), static_cast<unsigned long long>(count), detections, pace,
              r.p50, r.p99, r.max, r.arrival_fps);
  if (!json_path.empty()) {
    const nlohmann::json j{{"sent", count},         {"received", r.received}, {"rate_hz", rate},
                           {"detections", detections}, {"reliability", reliability}, {"busy_poll", busy_poll},
                           {"latency_us", {{"p50", r.p50}, {"p99", r.p99}, {"max", r.max}, {"mean", r.mean}}},
                           {"arrival_fps", r.arrival_fps}, {"send_s", send_s}};
    std::ofstream out(json_path);
    out << j.dump(2) << "\n";
    if (!out) {
      std::cerr << "cort-ping: error: cannot write " << json_path << "\n";
      return 1;
    }
  }
  if (r.received < count) {
    std::cerr << "cort-ping: " << (count - r.received) << " messages lost\n";
    return 1;
  }
  return code;
}
