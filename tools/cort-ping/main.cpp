// cort-ping: the latency and throughput of ONE bare DDS hop on this host, with the pipeline's own
// message type, QoS and reader queue, and no tracking. It is the floor under cort-replay ->
// cort-tracker -> cort-record (two such hops plus the tracking): tools/bench-pipeline.sh reports
// both side by side, so a pipeline figure can be read against what DDS alone costs on the machine.
// The work is PingHop's (ping_hop.hpp); main parses, builds, runs and prints.

#include <cstdio>
#include <iostream>
#include <stdexcept>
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

Images (--payload image): cort::msg::Image messages of --size pixels, --encoding bgr8 (raw) or
jpeg (--jpeg-quality), made by vision::toImageMessage as cort-detector does and read back by
vision::fromImageMessage as cort-reid does, on cort/ping_images with the QoS of cort/images
(RELIABLE here by default). The type has no stamp: the write time crosses through memory shared
with the forked subscriber. The hop is write -> take; making the message (the copy, or the JPEG
encoding: prepare_us) and reading it back (the copy, or the decoding: consume_us) are timed
apart, and the JSON has the data bytes. --payload shared-image: the bounded, plain
cort::msg::SharedImage (idl/cort_shared_image.idl, bgr8 up to 1280x720) written through
loan_sample and taken with loans, with Fast DDS data-sharing --data-sharing on or off.
tools/bench-images.sh runs them all.

Prints one line: messages received/sent, p50/p99/max latency in microseconds and the arrival
rate; --stats FILE (or --json FILE) writes them as JSON (sent, received, lost, latency_us p50
p99 max mean, arrival_fps, send_s and the options; for detections also dds_hop_us, stamp -> the
reader's listener took the sample on the Fast DDS receive thread, and handoff_us, listener -> the
consumer thread has it: the hop split in two). Nothing is tracked: this is what DDS alone costs
between two processes on this host, the floor of the tracking pipeline (two hops).

Domain: --domain, else CORT_DOMAIN_ID, else 0.
Security: --security DIR, else the CORT_SECURITY environment variable: DDS Security with that
profile (deploy/security/README.md: authenticated, access-controlled, encrypted); a missing or
bad file of it is an error naming the file (exit 1). Without either: unsecured.
Exit status: 0 when every message arrived
(also --help, --version), 1 on a DDS failure, a lost message or an image that did not arrive
as sent, 2 on bad options.)";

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
  app.add_option("--warmup", pub.warmup, "Messages sent first and not measured (then the pace starts afresh)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  app.add_option("--detections", pub.detections, "Boxes per message")->capture_default_str()->check(CLI::Range(0, 100000));
  app.add_option("--reliability", reliability, "reliable or best-effort")
      ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
  std::string payload = "detections", size = "1280x720", encoding = "bgr8", data_sharing = "off";
  app.add_option("--payload", payload, "detections, image (cort::msg::Image) or shared-image (cort::msg::SharedImage)")
      ->capture_default_str()->check(CLI::IsMember({"detections", "image", "shared-image"}));
  app.add_option("--size", size, "Images: WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--encoding", encoding, "Images: bgr8 or jpeg (--payload image only)")
      ->capture_default_str()->check(CLI::IsMember({"bgr8", "jpeg"}));
  app.add_option("--jpeg-quality", pub.image.jpeg_quality, "Images: JPEG quality")->capture_default_str()->check(CLI::Range(1, 100));
  app.add_option("--data-sharing", data_sharing, "--payload shared-image: Fast DDS data-sharing on or off")
      ->capture_default_str()->check(CLI::IsMember({"on", "off"}));
  app::addCommonOptions(app, common, app::kDomain | app::kSecurity | app::kBusyPoll | app::kStats);
  app.get_option("--busy-poll")->description("The subscriber polls instead of sleeping (as cort-tracker --busy-poll)");
  app.add_option("--json", common.stats_path, "The same as --stats (kept for scripts)")->type_name("FILE");

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { pub.domain = cort::dds::resolveDomainId(common.domain); });
    app::checkOptions([&] {
      pub.payload = payload == "image" ? tools::PingPayload::Image
                    : payload == "shared-image" ? tools::PingPayload::SharedImage
                                                : tools::PingPayload::Detections;
      int w = 0, h = 0;
      char x = 0, rest = 0;
      if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 16 || h < 16 || w > 8192 || h > 8192)
        throw std::invalid_argument("--size: '" + size + "' is not WIDTHxHEIGHT with each in 16..8192");
      pub.image.width = w;
      pub.image.height = h;
      pub.image.encoding = vision::parseImageEncoding(encoding);
      pub.image.data_sharing = data_sharing == "on";
      if (pub.payload == tools::PingPayload::SharedImage && pub.image.encoding != vision::ImageEncoding::Bgr8)
        throw std::invalid_argument("--payload shared-image carries bgr8 only");
    });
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
    std::string what = std::to_string(pub.detections) + " boxes";
    if (pub.payload == tools::PingPayload::Image)
      what = size + " " + encoding;
    else if (pub.payload == tools::PingPayload::SharedImage)
      what = size + " shared-image, data-sharing " + data_sharing;
    std::printf("cort-ping: %llu/%llu messages, %s, %s: latency us p50 %.1f p99 %.1f max %.1f; %.0f messages/s\n",
                static_cast<unsigned long long>(s.received.received), static_cast<unsigned long long>(pub.count),
                what.c_str(), pace, s.received.p50_us, s.received.p99_us, s.received.max_us, s.received.arrival_fps);
    if (pub.payload == tools::PingPayload::Detections)
      std::printf("cort-ping: of which DDS to the reader's listener p50 %.1f p99 %.1f, listener to consumer p50 %.1f p99 %.1f\n",
                  s.received.dds_hop.p50_us, s.received.dds_hop.p99_us, s.received.handoff.p50_us,
                  s.received.handoff.p99_us);
    else
      std::printf("cort-ping: %.0f bytes a message; prepare us p50 %.1f p99 %.1f, consume us p50 %.1f p99 %.1f\n",
                  s.sent.bytes_mean, s.sent.prepare.p50_us, s.sent.prepare.p99_us, s.received.consume.p50_us,
                  s.received.consume.p99_us);
    std::fflush(stdout);
    stats.write(tools::toJson(s));
    if (s.received.bad_images > 0) {
      std::cerr << "cort-ping: " << s.received.bad_images << " images did not arrive as sent\n";
      return 1;
    }
    if (!s.complete()) {
      std::cerr << "cort-ping: " << (pub.count - s.received.received) << " messages lost\n";
      return 1;
    }
    return 0;
  });
}
