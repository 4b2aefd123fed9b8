// cort-detector: detects objects in images (a folder, a video file or a camera) and publishes
// them on cort/detections. The work is DetectorNode's (detector_node.hpp); main parses, builds,
// runs and prints.

#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/effective_config.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "detector_node.hpp"

using namespace cort;

namespace {

constexpr const char* kDescription = R"(cort-detector: detect objects in images and publish them on DDS.

SOURCE is a folder of images (.png .jpg .jpeg .bmp, in name order; a MOTChallenge img1/ folder
takes its sequence's name and frame rate from seqinfo.ini), a video file, or camera:N (V4L2
device /dev/videoN). Every image becomes a cort::msg::DetectionFrame on cort/detections: one
DDS stream (the source's name, or --stream), frames numbered from 0, stamp_ns the steady clock
at publication, the image size, and the class table of --config (cort-tracker refuses frames
whose table is not its own: run both with the same configuration). When the source ends, an
end_of_stream message ends the stream's run in the tracker.

Backend: motion (the only one so far, and the embedded default: no model file): OpenCV's MOG2
background subtraction for a static camera, the mask opened and closed, external contours as
boxes; a box's class comes from its shape (height / width): Pedestrian from 1.6, Cyclist from
1.05, Car below (the classes must be in the configuration). Objects are learnt as background
while they stand still.

A folder or file is published as fast as RELIABLE flow control allows (no frame is lost), or at
--rate frames per second; a camera as it delivers. --stats FILE writes frames, detections,
frames per second and the mean milliseconds per frame to read, detect and publish.

Domain: --domain, else CORT_DOMAIN_ID, else 0. Security: --security DIR, else CORT_SECURITY.
Exit status: 0 on success (also --help, --version), 1 on a bad source, image, configuration or
a DDS failure, 2 on bad command-line options, 130 when interrupted (SIGINT/SIGTERM).)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-detector"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  detector::DetectorNodeOptions options;
  std::string backend = "motion";
  app.add_option("SOURCE", options.source, "A folder of images, a video file, or camera:N")->required();
  app::addCommonOptions(app, common, app::kConfig | app::kSet | app::kDomain | app::kSecurity | app::kQuiet | app::kStats);
  app.get_option("--config")->description("YAML file or preset name for the class names (default: kitti)");
  app.get_option("--quiet")->description("No start-up and progress lines (the summary still prints)");
  app.add_option("--stream", options.stream, "Stream name (default: the source's name; at most 80 bytes)");
  app.add_option("--backend", backend, "Detection backend")->capture_default_str()->check(CLI::IsMember({"motion"}));
  app.add_option("--min-area", options.motion.min_area, "motion: smallest box, pixels")
      ->capture_default_str()->check(app::numberIn(0.0, 1e9));
  app.add_option("--history", options.motion.history, "motion: frames the background model remembers")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  app.add_option("--var-threshold", options.motion.var_threshold, "motion: MOG2 foreground threshold")
      ->capture_default_str()->check(app::numberIn(0.1, 1e6));
  app.add_option("--rate", options.rate, "Frames per second for a folder or file (default: as fast as flow control allows)")
      ->check(app::numberIn(0.001, 1e6));
  app.add_option("--frames", options.max_frames, "Stop after N frames (0 = the whole source)")
      ->capture_default_str()->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  app::addSubscriberWaitOptions(app, options.wait_subscribers, options.wait_timeout_s);

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    options.security = common.security;
    options.classes = ClassNames(app::effectiveConfig(common).config.tracker.classes);
    options.progress = !common.quiet;
    cort::dds::installShutdownHandlers();
    app::StatsFile stats(common.stats_path, "cort-detector");

    detector::DetectorNode node(std::move(options));
    node.run();
    const detector::DetectorSummary& s = node.summary();
    std::printf("detected %llu objects in %llu frames in %.3f s (%.1f frames/s; per frame: read %.2f ms, detect %.2f ms, "
                "publish %.2f ms)\n",
                static_cast<unsigned long long>(s.detections), static_cast<unsigned long long>(s.frames), s.seconds,
                s.frames_per_second, s.read_ms, s.detect_ms, s.publish_ms);
    std::fflush(stdout);
    stats.write(detector::toJson(s));
    if (s.interrupted) {
      std::cerr << "cort-detector: interrupted\n";
      return 130;
    }
    return 0;
  });
}
