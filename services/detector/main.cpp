// cort-detector: detects objects in images (a folder, a video file or a camera) and publishes
// them on cort/detections. The work is DetectorNode's (detector_node.hpp); main parses, builds,
// runs and prints.

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/app/common_options.hpp"
#include "cort/app/config_search.hpp"
#include "cort/app/option_checks.hpp"
#include "cort/app/option_config.hpp"
#include "cort/app/run_main.hpp"
#include "cort/app/stats_file.hpp"
#include "cort/config/service_option_tables.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "detector_config.hpp"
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
end_of_stream message ends the stream's run in the tracker. A source that fails mid-stream (a
camera that stops delivering, an image that is gone, does not decode or has another size) ends
the stream the same way after the frames before it; the error names the file or camera and the
frame, and cort-detector exits 1 (--stats: source_error).

The configuration (-c FILE.yaml, else $CORT_DETECTOR_CONFIG, else the configuration directory's
detector.yaml: docs/operating.md; deploy/config/README.md has every key, deploy/config/detector/
has samples) chooses the backend and sets its options; --set KEY=VALUE overrides a key and
--print-config prints the result. Its `classes` key names the tracker configuration (file or
preset, default kitti) whose class table the detections carry; -c PRESET, a tracker preset
name as before, sets just that. The backend options below are shortcuts for --set, applied
after it.

Backends (`backend`, --backend):
  motion   the embedded default, no file needed: OpenCV's MOG2 background subtraction for a
           static camera, the mask opened and closed, external contours as boxes; a box's class
           comes from its shape (height / width): Pedestrian from 1.6, Cyclist from 1.05, Car
           below (the classes must be in the configuration). Objects are learnt as background
           while they stand still.
  onnx     a YOLO model of yours in ONNX (--model, --model-classes: one name per line), run by
           OpenCV dnn: letterboxed to --input-size, outputs [1, 4+nc, N] (YOLOv8, YOLO11) or
           [1, N, 5+nc] (YOLOv5) told apart by shape (--layout), per-class NMS, model classes
           mapped to the configuration's by --class-map (model=ours,...; default: same names).
           No weights ship with CORT and none are downloaded.
  hog      OpenCV's built-in HOG people detector; every detection is --detect-class.
  cascade  a Haar or LBP cascade file (--cascade, e.g. Debian opencv-data's
           /usr/share/opencv4/haarcascades/haarcascade_fullbody.xml); class --detect-class.

With --publish-images every image also goes on cort/images (before its detections), JPEG by
default or raw bgr8 (--image-encoding), RELIABLE by default so cort-reid sees every frame.

A folder or file is published as fast as RELIABLE flow control allows (no frame is lost), or at
--rate frames per second; a camera as it delivers. --stats FILE writes frames, detections,
frames per second and the mean milliseconds per frame to read, detect and publish.

Health: every --health-period seconds (default 1; 0: none) it publishes its state and frames
published on cort/health; cort-status shows it.
Domain: --domain, else CORT_DOMAIN_ID, else 0. Security: --security DIR, else CORT_SECURITY.
Exit status: 0 on success (also --help, --version), 1 on a bad source, image, configuration or
a DDS failure, 2 on bad command-line options, 130 when interrupted (SIGINT/SIGTERM).)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-detector"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  detector::DetectorNodeOptions options;
  app.add_option("SOURCE", options.source, "A folder of images, a video file, or camera:N (required unless --print-config)");
  app::addCommonOptions(app, common,
                        app::kConfig | app::kSet | app::kPrintConfig | app::kDomain | app::kSecurity | app::kQuiet |
                            app::kStats | app::kHealth);
  app.get_option("--config")
      ->description("cort-detector YAML file (deploy/config/README.md); or a tracker preset name: its classes" +
                    app::searchOrderHelp(app::detectorConfigKind()));
  app.get_option("--set")->description("KEY=VALUE on top of the configuration, e.g. backend=onnx (repeatable; VALUE is YAML)");
  app.get_option("--quiet")->description("No start-up and progress lines (the summary still prints)");
  app.add_option("--stream", options.stream, "Stream name (default: the source's name; at most 80 bytes)");
  // Shortcuts for --set KEY=VALUE: the configuration's reader checks them as it checks the file.
  std::vector<std::string> shortcuts;
  const auto shortcut = [&](const std::string& name, const std::string& key, const std::string& help, bool quoted) {
    return app.add_option_function<std::string>(
        name, [&shortcuts, key, quoted](const std::string& v) { shortcuts.push_back(key + "=" + (quoted ? app::yamlQuoted(v) : v)); },
        help + " (--set " + key + ")");
  };
  shortcut("--backend", "backend", "Detection backend: motion, onnx, hog or cascade", false);
  shortcut("--model", "onnx.model", "onnx: the model file", true);
  shortcut("--model-classes", "onnx.class_names", "onnx: the model's class names, one per line", true);
  app.add_option_function<std::string>(
      "--class-map",
      [&](const std::string& list) {
        std::string map;
        for (const std::string& pair : app::splitList(list)) {
          const auto eq = pair.find('=');
          if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size())
            throw CLI::ValidationError("--class-map", "'" + pair + "' is not MODEL=CLASS");
          map += (map.empty() ? "" : ", ") + app::yamlQuoted(pair.substr(0, eq)) + ": " + app::yamlQuoted(pair.substr(eq + 1));
        }
        shortcuts.push_back("onnx.class_map={" + map + "}");
      },
      "onnx: model class to configuration class, e.g. person=Pedestrian,car=Car (--set onnx.class_map)");
  app.add_option_function<std::string>(
      "--input-size",
      [&](const std::string& size) {
        int w = 0, h = 0;
        char x = 0, rest = 0;
        if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X'))
          throw CLI::ValidationError("--input-size", "must be WxH (got '" + size + "')");
        shortcuts.push_back("onnx.input_size=[" + std::to_string(w) + ", " + std::to_string(h) + "]");
      },
      "onnx: the model's input, WxH (--set onnx.input_size)");
  shortcut("--layout", "onnx.layout", "onnx: output layout: auto, v8 or v5", false);
  shortcut("--score-threshold", "onnx.conf_threshold", "onnx: lowest score kept", false);
  shortcut("--nms-threshold", "onnx.nms_iou", "onnx: IoU above which the lower-scored box of a class goes", false);
  app.add_flag_callback("--publish-images", [&] { shortcuts.push_back("images.publish=true"); },
                        "Also publish each image on cort/images, for cort-reid (--set images.publish)");
  shortcut("--image-encoding", "images.encoding", "cort/images encoding: bgr8 (raw) or jpeg", false);
  shortcut("--image-reliability", "images.reliability", "cort/images: reliable or best-effort", false);
  shortcut("--cascade", "cascade.file", "cascade: the cascade file", true);
  app.add_option_function<std::string>(
      "--detect-class",
      [&](const std::string& c) {
        shortcuts.push_back("hog.class=" + app::yamlQuoted(c));
        shortcuts.push_back("cascade.class=" + app::yamlQuoted(c));
      },
      "hog, cascade: the class of every detection (--set hog.class, cascade.class)");
  shortcut("--min-area", "motion.min_area", "motion: smallest box, pixels", false);
  shortcut("--history", "motion.history", "motion: frames the background model remembers", false);
  shortcut("--var-threshold", "motion.var_threshold", "motion: MOG2 foreground threshold", false);
  app.add_option("--rate", options.rate, "Frames per second for a folder or file (default: as fast as flow control allows)")
      ->check(app::numberIn(0.001, 1e6));
  app.add_option("--frames", options.max_frames, "Stop after N frames (0 = the whole source)")
      ->capture_default_str()->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  app::addSubscriberWaitOptions(app, options.wait_subscribers, options.wait_timeout_s);

  return app::runMain(app, argc, argv, [&] {
    app::checkOptions([&] { options.domain = cort::dds::resolveDomainId(common.domain); });
    options.security = common.security;
    options.health_period_s = common.health_period_s;
    // -c (or $CORT_DETECTOR_CONFIG, or the configuration directory's detector.yaml; config_search.hpp).
    // A tracker preset's name sets the class table alone, as cort-detector took before it had a
    // configuration of its own.
    const app::ConfigLocation where = app::locateConfig(common.config, app::detectorConfigKind());
    const std::string file = where.path;
    std::vector<std::string> overrides;
    if (!where.preset.empty()) overrides.push_back("classes=" + app::yamlQuoted(where.preset));
    overrides.insert(overrides.end(), common.overrides.begin(), common.overrides.end());
    overrides.insert(overrides.end(), shortcuts.begin(), shortcuts.end());
    const config::OptionValues values = app::effectiveOptions(config::detectorOptionTable(), file, overrides);
    if (common.print_config) {
      std::cout << config::optionsYaml(config::detectorOptionTable(), values);
      return 0;
    }
    if (options.source.empty()) throw app::UsageError("SOURCE is required");
    detector::applyDetectorConfig(values, options);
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
    return s.source_error.empty() ? 0 : 1;  // the node logged it, with the frames it sent
  });
}
