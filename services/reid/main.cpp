// cort-reid: appearance embeddings for the detections of each frame, from its image. The work
// is ReidNode's (reid_node.hpp); main parses, builds, runs and prints.

#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "reid_node.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-reid: appearance embeddings for cort-tracker's stage 2.

Subscribes cort/detections and cort/images (cort-detector --publish-images), joins them by
stream and frame, crops each detection from its image and publishes one cort::msg::EmbeddingFrame
per frame on cort/embeddings: a row per detection, in the frame's order, model "hsv-stripes".
Run cort-tracker with --embeddings (and a --join-wait-ms that covers this process's delay).

--mode lazy (re-ID only when needed, as in the paper): joined frames wait here (64 per stream)
and only the detections cort-tracker asks for on cort/embedding_requests (reid.mode: lazy) are
embedded; the answer lists them in detection_index. A request whose frame is not here and never
will be, or whose indices do not fit it, is answered with an empty EmbeddingFrame (counted:
requests_without_frame, invalid_requests). docs/dds-interface.md has the protocol.

Model: hsv-stripes, the embedded default (no weights): the crop in --stripes horizontal stripes,
each a hue histogram of its coloured pixels (--hue-bins), a bin for its grey ones and a value
histogram (--value-bins), L2-normalised: stripes x (hue bins + 1 + value bins) dimensions.

Bounded: 64 unjoined frames per stream on each side (the oldest go, counted: unjoined), and
--max-streams streams. An end_of_stream ends a stream here too. --stats FILE writes frames,
embeddings, unjoined, invalid_images, invalid_detections, refused_streams, the request counts
(lazy) and the mean ms per frame to decode, crop and embed.

Domain: --domain, else CORT_DOMAIN_ID, else 0. Security: --security DIR, else CORT_SECURITY.
Exit status: 0 on success (also --help, --version), 1 on a DDS failure, 2 on bad options, 130
when interrupted (SIGINT/SIGTERM).)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-reid"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  reid::ReidNodeOptions options;
  std::string reliability = "reliable";
  app::addCommonOptions(app, common, app::kDomain | app::kSecurity | app::kQuiet | app::kStats);
  app.add_option("--stripes", options.hsv.stripes, "hsv-stripes: horizontal stripes")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--hue-bins", options.hsv.hue_bins, "hsv-stripes: hue bins per stripe")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--value-bins", options.hsv.value_bins, "hsv-stripes: value bins per stripe")
      ->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--image-reliability", reliability, "cort/images reader: reliable or best-effort")
      ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
  app.add_option("--frames", options.max_frames, "Exit after N frames embedded (0 = run until stopped)")->capture_default_str();
  app.add_option("--idle-timeout", options.idle_timeout_s, "Exit S seconds after the last input, once some came (0 = never)")
      ->capture_default_str()->check(app::seconds());
  std::string mode = "eager";
  app.add_option("--mode", mode, "eager: embed every detection; lazy: only those cort-tracker asks for on cort/embedding_requests")
      ->capture_default_str()->check(CLI::IsMember({"eager", "lazy"}));
  app::StreamLimits limits;
  app::addMaxStreamsOption(app, limits, "more are refused and counted");

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    options.security = common.security;
    options.image_reliability =
        reliability == "best-effort" ? cort::dds::Reliability::BestEffort : cort::dds::Reliability::Reliable;
    options.max_streams = limits.max_streams;
    options.mode = mode == "lazy" ? reid::ReidMode::Lazy : reid::ReidMode::Eager;
    options.progress = !common.quiet;
    cort::dds::installShutdownHandlers();
    app::StatsFile stats(common.stats_path, "cort-reid");
    const bool options_mode_lazy = options.mode == reid::ReidMode::Lazy;
    reid::ReidNode node(std::move(options));
    node.run();
    const reid::ReidSummary& s = node.summary();
    std::printf("embedded %llu detections in %llu frames (%.2f ms per frame); %llu unjoined, %llu invalid images",
                static_cast<unsigned long long>(s.embeddings), static_cast<unsigned long long>(s.frames), s.embed_ms,
                static_cast<unsigned long long>(s.unjoined), static_cast<unsigned long long>(s.invalid_images));
    if (options_mode_lazy)
      std::printf("; %llu requests (%llu answered, %llu without frame, %llu invalid)",
                  static_cast<unsigned long long>(s.requests), static_cast<unsigned long long>(s.requests_answered),
                  static_cast<unsigned long long>(s.requests_without_frame), static_cast<unsigned long long>(s.invalid_requests));
    std::printf("\n");
    std::fflush(stdout);
    stats.write(reid::toJson(s));
    if (s.interrupted) {
      std::cerr << "cort-reid: interrupted\n";
      return 130;
    }
    return 0;
  });
}
