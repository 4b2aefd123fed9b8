// cort-replay: publishes recorded detections (and embeddings) on DDS, frame by frame, at the
// recorded rate or faster, so the tracker service can be run on datasets as if from a camera.
// The work is ReplayNode's (replay_node.hpp); main parses, builds, runs and prints.

#include <charconv>
#include <cstdio>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/config_search.hpp"
#include "cort/app/effective_config.hpp"
#include "cort/app/input_options.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "replay_node.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-replay: publish recorded detections on DDS.

Reads the detection sequences of INPUT (the layouts cort-track accepts) and publishes every frame
as a cort::msg::DetectionFrame on cort/detections, and, with --embeddings, a cort::msg::EmbeddingFrame on
cort/embeddings (every frame; dimension 0 when a frame has none). One DDS stream (the `stream`
key) per sequence, named after the sequence (--stream renames a single one). Sequences are
published one after another; once a sequence's frames are acknowledged, an end_of_stream
DetectionFrame (no detections) ends its stream, so the tracker ends the stream's run and frees
it, and recorders close the stream's file as the replay goes. DetectionFrame.stamp_ns is the
steady clock at publication, so a subscriber on the same host can measure latency; frame_rate
is 0, so the tracker counts missing frames by frame number (the stamps follow the replay's pace,
not the camera's).

INPUT layouts (--format auto tells them apart):
  kitti      a KITTI tracking label_02-layout file (18th column = score) or a folder of them
  mot        a MOTChallenge det.txt, a sequence folder with det/det.txt (and seqinfo.ini), or a
             folder of sequence folders
  pointrcnn  a root holding Pedestrian/ Car/ Cyclist/ with <sequence>.txt in each

Class names come from --config (a YAML file or preset: default, kitti, mot, synthetic) and
--set; without --config $CORT_CONFIG, then the configuration directory's tracker.yaml
(docs/operating.md), else the preset matching the input: mot for MOT input, else kitti (the
rule every CORT tool follows). Every DetectionFrame carries that class table (class_names), and
cort-tracker refuses frames whose table is not its own, naming both: track MOT input with
cort-tracker -c mot.

Rate: --rate HZ, default the recorded rate (MOT seqinfo.ini frameRate, else 10 Hz as KITTI),
times --speed. --max-speed publishes as fast as RELIABLE flow control allows, without loss.
Image size in the messages: seqinfo.ini imWidth x imHeight, else 1242x375, or --image-size.

Before publishing, waits up to --wait-timeout seconds for --wait-subscribers matched readers of
cort/detections (and of cort/embeddings when used); without them it warns and publishes anyway.
At the end it waits for every RELIABLE sample to be acknowledged and prints
"published N frames (M detections) in T s"; --stats FILE writes the figures as JSON (frames,
detections, seconds, frames_per_second, ends, interrupted, per stream).

Streams: the writers hold --max-streams streams at once; a sequence's stream is released once its
end_of_stream is acknowledged. A stream that cannot be registered (the writer holds its limit:
readers that never acknowledge the ends) is an error naming the stream and the limit, exit 1.
What a subscriber's DDS reader drops (a full instance table) it counts itself: cort-tracker's
refused_frames and dds_rejected.

Health: every --health-period seconds (default 1; 0: none) it publishes its state and frames
published on cort/health; cort-status shows it.
Domain: --domain, else the CORT_DOMAIN_ID environment variable, else 0.
Security: --security DIR, else the CORT_SECURITY environment variable: DDS Security with that
profile (deploy/security/README.md: authenticated, access-controlled, encrypted); a missing or
bad file of it is an error naming the file (exit 1). Without either: unsecured.
Exit status: 0 on success (also --help, --version), 1 on bad input or configuration or a DDS
failure, 2 on bad command-line options, 130 when interrupted (SIGINT/SIGTERM: it still shuts
down cleanly, prints the summary and writes --stats).)";

// --rate and --speed are in [kMinRate, kMaxRate]: their product, the pace, is then a period
// between 1 ps (0 ns: as fast as flow control allows) and 10^6 s, never an overflow.
constexpr double kMinRate = 1e-3, kMaxRate = 1e6;

// "1242x375": digits only (sscanf's %u would take "-5" as 4294967291), each in 1..10^6.
std::pair<std::uint32_t, std::uint32_t> parseImageSize(const std::string& s) {
  const auto fail = [&] {
    throw app::UsageError("--image-size must be WxH, e.g. 1242x375, each in 1..1000000 (got '" + s + "')");
  };
  const std::size_t x = s.find_first_of("xX");
  if (x == std::string::npos) fail();
  const auto number = [&](const char* begin, const char* end) {
    std::uint32_t v = 0;
    const auto [ptr, error] = std::from_chars(begin, end, v);
    if (begin == end || error != std::errc() || ptr != end || v == 0 || v > 1000000) fail();
    return v;
  };
  return {number(s.data(), s.data() + x), number(s.data() + x + 1, s.data() + s.size())};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-replay"};
  app.get_formatter()->column_width(34);
  app::InputOptions input;
  app::CommonOptions common;
  tools::ReplayNodeOptions options;
  std::string reliability = "reliable", image_size;
  app::addInputOptions(app, input);
  app::addCommonOptions(app, common, app::kConfig | app::kSet | app::kDomain | app::kSecurity | app::kQuiet | app::kStats | app::kHealth);
  app.get_option("--config")->description("YAML file or preset name for the class names" +
                                            app::searchOrderHelp(app::trackerConfigKind()) +
                                            "; else kitti, or mot for MOT input");
  app.get_option("--embeddings")->description("Embeddings CSV, or a folder of <sequence>.csv; also publishes cort/embeddings");
  app.get_option("--quiet")->description("No progress and no per-sequence lines (the summary still prints)");
  app.add_option("--stream", options.stream,
                 "Stream name for a single sequence (default: the sequence name; at most 80 bytes, no control "
                 "characters)");
  app.add_option("--rate", options.rate, "Frames per second (default: the recorded rate: seqinfo frameRate, else 10)")
      ->check(app::numberIn(kMinRate, kMaxRate));
  app.add_option("--speed", options.speed, "Multiple of the rate, e.g. 2 = twice as fast")
      ->capture_default_str()->check(app::numberIn(kMinRate, kMaxRate));
  app.add_flag("--max-speed", options.max_speed, "As fast as RELIABLE flow control allows (no pacing, no loss)");
  app.add_option("--reliability", reliability, "reliable or best-effort (detections and embeddings)")
      ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
  app::addSubscriberWaitOptions(app, options.wait_subscribers, options.wait_timeout_s);
  app.add_option("--image-size", image_size, "WxH written in the messages (default: seqinfo, else 1242x375)");
  app::StreamLimits limits;
  app::addMaxStreamsOption(app, limits, "one more cannot be registered: an error, exit 1");

  return app::runMain(app, argc, argv, [&] {
    if (!image_size.empty()) options.image_size = parseImageSize(image_size);
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    options.security = common.security;
    options.health_period_s = common.health_period_s;
    options.reliability = reliability == "best-effort" ? cort::dds::Reliability::BestEffort : cort::dds::Reliability::Reliable;
    if (options.max_speed && options.reliability == cort::dds::Reliability::BestEffort)
      std::cerr << "cort-replay: warning: --max-speed with best-effort may lose frames\n";
    cort::dds::installShutdownHandlers();
    std::vector<std::string> notes;
    options.sequences = app::discoverInputs(input, notes);
    options.classes = ClassNames(app::effectiveConfig(common, options.sequences.front().format).config.tracker.classes);
    for (const auto& n : notes) std::cerr << "cort-replay: " << n << "\n";
    options.embeddings = !input.embeddings.empty();
    options.progress = !common.quiet;
    options.max_streams = limits.max_streams;
    app::StatsFile stats(common.stats_path, "cort-replay");

    tools::ReplayNode node(std::move(options));
    node.run();
    const tools::ReplaySummary& s = node.summary();
    std::printf("published %llu frames (%llu detections) in %.3f s (%.0f frames/s)\n",
                static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.detections), s.seconds,
                s.frames_per_second);
    std::fflush(stdout);
    stats.write(tools::toJson(s));
    if (s.interrupted) {
      std::cerr << "cort-replay: interrupted\n";
      return 130;
    }
    return 0;
  });
}
