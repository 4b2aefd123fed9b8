// cort-reid: appearance embeddings for the detections of each frame, from its image. The work
// is ReidNode's (reid_node.hpp); main parses, builds, runs and prints.

#include <cstdio>
#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/config_search.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/option_config.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/config/service_option_tables.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "reid_config.hpp"
#include "reid_node.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-reid: appearance embeddings for cort-tracker's stage 2.

Subscribes cort/detections and cort/images (cort-detector --publish-images), joins them by
stream and frame, crops each detection from its image and publishes one cort::msg::EmbeddingFrame
per frame on cort/embeddings: a row per detection, in the frame's order, and the model's name.
Run cort-tracker with --embeddings (and a --join-wait-ms that covers this process's delay).

The configuration (-c FILE.yaml, else $CORT_REID_CONFIG, else the configuration directory's
reid.yaml: docs/operating.md; deploy/config/README.md has every key, deploy/config/reid/ has
samples) chooses the backend; --set KEY=VALUE overrides a key (--stripes, --hue-bins,
--value-bins and --image-reliability are shortcuts for it, applied after) and --print-config
prints the result.
  hsv-stripes  the embedded default (no weights): the crop in hsv.stripes horizontal stripes,
               each a hue histogram of its coloured pixels, a bin for its grey ones and a value
               histogram, L2-normalised: stripes x (hue bins + 1 + value bins) dimensions.
  onnx         an NCHW re-ID network of yours (OSNet-style) through OpenCV dnn: crops resized
               to onnx.input_size, normalised by onnx.mean and onnx.std, run onnx.batch at a
               time; the output [N, D] or [N, D, 1, 1] is L2-normalised here. Model "onnx:FILE".

mode: lazy (--mode lazy; re-ID only when needed, as in the paper): joined frames wait here (64
per stream) and only the detections cort-tracker asks for on cort/embedding_requests (its key
reid.mode: lazy) are embedded; the answer lists them in detection_index. A request whose frame
is not here and never will be is answered with an empty EmbeddingFrame (counted:
requests_without_frame); one whose indices do not fit it is not answered (invalid_requests).
docs/dds-interface.md has the protocol. limits.max_per_class embeds at most N detections of a
class per frame, its highest scores, in either mode (the others counted: limited).

Bounded: 64 unjoined frames per stream on each side (the oldest go, counted: unjoined), and
--max-streams streams. An end_of_stream ends a stream here too. --stats FILE writes frames,
embeddings, unjoined, invalid_images, invalid_detections, refused_streams, the request counts
(lazy) and the mean ms per frame to decode, crop and embed.

Health: every --health-period seconds (default 1; 0: none) it publishes its state, frames
embedded, dropped, lost and invalid input on cort/health; cort-status shows it.
Domain: --domain, else CORT_DOMAIN_ID, else 0. Security: --security DIR, else CORT_SECURITY.
Exit status: 0 on success (also --help, --version), 1 on a bad configuration or model or a DDS
failure, 2 on bad options, 130 when interrupted (SIGINT/SIGTERM).)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-reid"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  reid::ReidNodeOptions options;
  app::addCommonOptions(app, common,
                        app::kConfig | app::kSet | app::kPrintConfig | app::kDomain | app::kSecurity | app::kQuiet |
                            app::kStats | app::kHealth);
  app.get_option("--config")->description("cort-reid YAML file (deploy/config/README.md); none: the defaults" +
                                              app::searchOrderHelp(app::reidConfigKind()));
  app.get_option("--set")->description("KEY=VALUE on top of the configuration, e.g. backend=onnx (repeatable; VALUE is YAML)");
  // Shortcuts for --set KEY=VALUE: the configuration's reader checks them as it checks the file.
  std::vector<std::string> shortcuts;
  for (const auto& [name, key, help] :
       {std::tuple{"--stripes", "hsv.stripes", "hsv-stripes: horizontal stripes"},
        std::tuple{"--hue-bins", "hsv.hue_bins", "hsv-stripes: hue bins per stripe"},
        std::tuple{"--value-bins", "hsv.value_bins", "hsv-stripes: value bins per stripe"},
        std::tuple{"--image-reliability", "images.reliability", "cort/images reader: reliable or best-effort"},
        std::tuple{"--mode", "mode", "eager: embed every detection; lazy: only those cort-tracker asks for"}}) {
    app.add_option_function<std::string>(
        name, [&shortcuts, key = std::string(key)](const std::string& v) { shortcuts.push_back(key + "=" + v); },
        std::string(help) + " (--set " + key + ")");
  }
  app.add_option("--frames", options.max_frames, "Exit after N frames embedded (0 = run until stopped)")->capture_default_str();
  app.add_option("--idle-timeout", options.idle_timeout_s, "Exit S seconds after the last input, once some came (0 = never)")
      ->capture_default_str()->check(app::seconds());
  app::StreamLimits limits;
  app::addMaxStreamsOption(app, limits, "more are refused and counted");

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    options.security = common.security;
    options.health_period_s = common.health_period_s;
    std::vector<std::string> overrides = common.overrides;
    overrides.insert(overrides.end(), shortcuts.begin(), shortcuts.end());
    // -c, else $CORT_REID_CONFIG, else the configuration directory's reid.yaml (config_search.hpp).
    const std::string file = app::locateConfig(common.config, app::reidConfigKind()).path;
    const config::OptionValues values = app::effectiveOptions(config::reidOptionTable(), file, overrides);
    if (common.print_config) {
      std::cout << config::optionsYaml(config::reidOptionTable(), values);
      return 0;
    }
    reid::applyReidConfig(values, options);
    options.max_streams = limits.max_streams;
    options.progress = !common.quiet;
    cort::dds::installShutdownHandlers();
    app::StatsFile stats(common.stats_path, "cort-reid");
    const bool lazy = options.mode == reid::ReidMode::Lazy;
    reid::ReidNode node(std::move(options));
    node.run();
    const reid::ReidSummary& s = node.summary();
    std::printf("embedded %llu detections in %llu frames (%.2f ms per frame); %llu unjoined, %llu invalid images",
                static_cast<unsigned long long>(s.embeddings), static_cast<unsigned long long>(s.frames), s.embed_ms,
                static_cast<unsigned long long>(s.unjoined), static_cast<unsigned long long>(s.invalid_images));
    if (lazy)
      std::printf("; %llu requests (%llu answered, %llu without frame, %llu invalid)",
                  static_cast<unsigned long long>(s.requests), static_cast<unsigned long long>(s.requests_answered),
                  static_cast<unsigned long long>(s.requests_without_frame), static_cast<unsigned long long>(s.invalid_requests));
    if (s.limited > 0) std::printf("; %llu over limits.max_per_class", static_cast<unsigned long long>(s.limited));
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
