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
end_of_stream message ends the stream's run in the tracker. A source that fails mid-stream (a
camera that stops delivering, an image that is gone, does not decode or has another size) ends
the stream the same way after the frames before it; the error names the file or camera and the
frame, and cort-detector exits 1 (--stats: source_error).

Backends (--backend):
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

Domain: --domain, else CORT_DOMAIN_ID, else 0. Security: --security DIR, else CORT_SECURITY.
Exit status: 0 on success (also --help, --version), 1 on a bad source, image, configuration or
a DDS failure, 2 on bad command-line options, 130 when interrupted (SIGINT/SIGTERM).)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-detector"};
  app.get_formatter()->column_width(34);
  app::CommonOptions common;
  detector::DetectorNodeOptions options;
  app.add_option("SOURCE", options.source, "A folder of images, a video file, or camera:N")->required();
  app::addCommonOptions(app, common, app::kConfig | app::kSet | app::kDomain | app::kSecurity | app::kQuiet | app::kStats);
  app.get_option("--config")->description("YAML file or preset name for the class names (default: kitti)");
  app.get_option("--quiet")->description("No start-up and progress lines (the summary still prints)");
  app.add_option("--stream", options.stream, "Stream name (default: the source's name; at most 80 bytes)");
  std::string class_map, input_size, layout = "auto";
  app.add_option("--backend", options.backend, "Detection backend: motion, onnx, hog or cascade")
      ->capture_default_str()->check(CLI::IsMember({"motion", "onnx", "hog", "cascade"}));
  app.add_option("--model", options.onnx.model, "onnx: the model file");
  app.add_option("--model-classes", options.onnx.class_names, "onnx: the model's class names, one per line");
  app.add_option("--class-map", class_map, "onnx: model class to configuration class, e.g. person=Pedestrian,car=Car");
  app.add_option("--input-size", input_size, "onnx: the model's input, WxH (default 640x640)");
  app.add_option("--layout", layout, "onnx: output layout")->capture_default_str()->check(CLI::IsMember({"auto", "v8", "v5"}));
  app.add_option("--score-threshold", options.onnx.score_threshold, "onnx: lowest score kept")
      ->capture_default_str()->check(app::numberIn(0.0, 1.0));
  app.add_option("--nms-threshold", options.onnx.nms_threshold, "onnx: IoU above which the lower-scored box of a class goes")
      ->capture_default_str()->check(app::numberIn(0.01, 1.0));
  std::string image_encoding = "jpeg", image_reliability = "reliable";
  app.add_flag("--publish-images", options.publish_images, "Also publish each image on cort/images (for cort-reid)");
  app.add_option("--image-encoding", image_encoding, "cort/images encoding: bgr8 (raw) or jpeg")
      ->capture_default_str()->check(CLI::IsMember({"bgr8", "jpeg"}));
  app.add_option("--image-reliability", image_reliability, "cort/images: reliable (cort-reid sees every frame) or best-effort")
      ->capture_default_str()->check(CLI::IsMember({"reliable", "best-effort"}));
  app.add_option("--cascade", options.classic.cascade, "cascade: the cascade file");
  app.add_option("--detect-class", options.classic.class_name, "hog, cascade: the class of every detection")
      ->capture_default_str();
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
    app::checkOptions([&] {
      if (options.backend == "onnx" && (options.onnx.model.empty() || options.onnx.class_names.empty()))
        throw std::invalid_argument("--backend onnx needs --model and --model-classes");
      if (options.backend == "cascade" && options.classic.cascade.empty())
        throw std::invalid_argument("--backend cascade needs --cascade FILE");
      for (const std::string& pair : app::splitList(class_map)) {
        const auto eq = pair.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == pair.size())
          throw std::invalid_argument("--class-map: '" + pair + "' is not MODEL=CLASS");
        options.onnx.class_map[pair.substr(0, eq)] = pair.substr(eq + 1);
      }
      if (!input_size.empty()) {
        int w = 0, h = 0;
        char x = 0, rest = 0;
        if (std::sscanf(input_size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w < 8 ||
            h < 8 || w > 8192 || h > 8192)
          throw std::invalid_argument("--input-size must be WxH, each in 8..8192 (got '" + input_size + "')");
        options.onnx.input = {w, h};
      }
      options.image_encoding = vision::parseImageEncoding(image_encoding);
      options.image_reliability =
          image_reliability == "best-effort" ? cort::dds::Reliability::BestEffort : cort::dds::Reliability::Reliable;
      options.onnx.layout = layout == "v8" ? detector::YoloLayout::V8
                            : layout == "v5" ? detector::YoloLayout::V5
                                             : detector::YoloLayout::Auto;
    });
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
