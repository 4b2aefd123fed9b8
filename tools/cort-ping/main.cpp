// cort-ping: the latency and throughput of ONE bare DDS hop on this host, with the pipeline's own
// message type, QoS and reader queue, and no tracking. It is the floor under cort-replay ->
// cort-tracker -> cort-record (two such hops plus the tracking): tools/bench-pipeline.sh reports
// both side by side, so a pipeline figure can be read against what DDS alone costs on the machine.
// The work is PingHop's (ping_hop.hpp); main parses, builds, runs and prints.

#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "ping_hop.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-ping: one bare DDS hop, publisher process -> subscriber process.

Forks a subscriber process, then publishes --count cort::msg::DetectionFrame messages (--detections
boxes each, about 50 bytes per box) on the topic cort/ping with the QoS of cort/detections, at
--rate Hz, or with --rate 0 as fast as RELIABLE flow control allows (an acknowledgment wait every
half history, as cort-replay --max-speed does). The subscriber takes them through the same
listener queue as cort-tracker and cort-record and measures now - stamp_ns on the steady clock.

Prints one line: messages received/sent, p50/p99/max latency in microseconds and the arrival
rate; --stats FILE (or --json FILE) writes them as JSON (sent, received, lost, latency_us p50
p99 max mean, arrival_fps, send_s and the options). Nothing is tracked: this is what DDS alone costs
between two processes on this host, the floor of the tracking pipeline (two hops).

Domain: --domain, else CORT_DOMAIN_ID, else 0.
Security: --security DIR, else the CORT_SECURITY environment variable: DDS Security with that
profile (deploy/security/README.md: authenticated, access-controlled, encrypted); a missing or
bad file of it is an error naming the file (exit 1). Without either: unsecured.
Exit status: 0 when every message arrived
(also --help, --version), 1 on a DDS failure or a lost message, 2 on bad options.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-ping"};
  app.get_formatter()->column_width(30);
  app::CommonOptions common;
  tools::PingHopOptions options;
  tools::PingPublisherOptions& pub = options.publisher;
  std::string reliability = "reliable";
  app.add_option("--rate", pub.rate_hz, "Messages per second; 0 = as fast as flow control allows")
      ->capture_default_str()->check(app::nonNegativeNumber(1e6));
  app.add_option("--count", pub.count, "Messages to send")->capture_default_str()->check(CLI::Range(1, 10000000));
  app.add_option("--detections", pub.detections, "Boxes per message")->capture_default_str()->check(CLI::Range(0, 100000));
  app.add_option("--reliability", reliability, "reliable or best-effort")
      ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
  app::addCommonOptions(app, common, app::kDomain | app::kSecurity | app::kBusyPoll | app::kStats);
  app.get_option("--busy-poll")->description("The subscriber polls instead of sleeping (as cort-tracker --busy-poll)");
  app.add_option("--json", common.stats_path, "The same as --stats (kept for scripts)")->type_name("FILE");

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { pub.domain = cort::dds::resolveDomainId(common.domain); });
    pub.security = common.security;
    pub.reliability = reliability == "reliable" ? cort::dds::Reliability::Reliable : cort::dds::Reliability::BestEffort;
    options.subscriber_wait = common.busy_poll ? cort::dds::WaitMode::Spin : cort::dds::WaitMode::Block;
    app::StatsFile stats(common.stats_path, "cort-ping");
    cort::dds::installShutdownHandlers();

    tools::PingHop hop(options);
    hop.run();
    const tools::PingHopSummary& s = hop.summary();
    char pace[32] = "max speed";
    if (pub.rate_hz > 0) std::snprintf(pace, sizeof pace, "%g Hz", pub.rate_hz);
    std::printf("cort-ping: %llu/%llu messages, %d boxes, %s: latency us p50 %.1f p99 %.1f max %.1f; %.0f messages/s\n",
                static_cast<unsigned long long>(s.received.received), static_cast<unsigned long long>(pub.count),
                pub.detections, pace, s.received.p50_us, s.received.p99_us, s.received.max_us, s.received.arrival_fps);
    std::fflush(stdout);
    stats.write(tools::toJson(s));
    if (!s.complete()) {
      std::cerr << "cort-ping: " << (pub.count - s.received.received) << " messages lost\n";
      return 1;
    }
    return 0;
  });
}
