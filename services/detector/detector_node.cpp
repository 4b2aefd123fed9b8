#include "detector_node.hpp"

#include <chrono>
#include <iostream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stamp.hpp"

namespace cort::detector {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::unique_ptr<DetectorBackend> makeBackend(const DetectorNodeOptions& o) {
  if (o.backend == "motion") return std::make_unique<MotionDetector>(o.motion, o.classes);
  if (o.backend == "onnx") return std::make_unique<YoloDetector>(o.onnx, o.classes);
  if (o.backend == "hog" || o.backend == "cascade") {
    OpenCvObjectOptions classic = o.classic;
    classic.kind = o.backend == "hog" ? OpenCvObjectOptions::Kind::Hog : OpenCvObjectOptions::Kind::Cascade;
    return std::make_unique<OpenCvObjectDetector>(classic, o.classes);
  }
  throw std::invalid_argument("unknown backend '" + o.backend + "' (motion, onnx, hog or cascade)");
}

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

DetectorNode::DetectorNode(DetectorNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log ? *options_.log : std::cerr),
      source_(options_.source),
      backend_(makeBackend(options_)),
      participant_("cort-detector", options_.domain, options_.security) {
  if (options_.stream.empty()) options_.stream = source_.name();
  dds::checkStreamName(options_.stream, "stream name (the source's name; rename it with --stream)");
  detections_ = std::make_unique<DetectionsWriter>(participant_, dds::topic::kDetections, dds::detectionsQos());
  if (options_.publish_images)
    images_ = std::make_unique<ImagesWriter>(participant_, dds::topic::kImages, dds::imagesQos(options_.image_reliability));
  summary_.domain = participant_.domainId();
  summary_.stream = options_.stream;
  health_ = std::make_unique<dds::HealthPublisher>(participant_, "cort-detector", options_.health_period_s);
}

DetectorNode::~DetectorNode() = default;

void DetectorNode::pollHealth(msg::HealthState state) {
  health_->poll([this] { return dds::HealthFigures{summary_.frames, 0, 0, 0}; }, state);
}

bool DetectorNode::stopping() const { return stop_ || dds::shutdownRequested(); }

bool DetectorNode::waitForAcknowledgments() {
  while (!stopping()) {
    if (detections_->waitForAcknowledgments(100ms)) return true;
    pollHealth();
  }
  return false;
}

void DetectorNode::run() {
  if (options_.wait_subscribers > 0) {
    if (options_.progress)
      log_ << "cort-detector: domain " << summary_.domain << ", stream '" << options_.stream << "', waiting for "
           << options_.wait_subscribers << " subscriber(s)\n";
    const auto deadline = Clock::now() + std::chrono::duration<double>(options_.wait_timeout_s);
    bool matched = false;
    // With images, a subscriber of them too (cort-reid): its first frames must not be lost.
    while (!stopping() && !(matched = detections_->waitForReaders(options_.wait_subscribers, 50ms) &&
                                      (!images_ || images_->waitForReaders(1, 0ms)))) {
      if (Clock::now() >= deadline) break;
      pollHealth(msg::HEALTH_STARTING);
    }
    summary_.subscribers_matched = matched;
    if (!matched && !stopping())
      log_ << "cort-detector: warning: fewer than " << options_.wait_subscribers << " subscriber(s) after "
           << options_.wait_timeout_s << " s; publishing anyway\n";
  }
  // RELIABLE KEEP_LAST replaces unacknowledged samples once the history is full: unpaced, wait
  // for acknowledgments every half history, as cort-replay does.
  constexpr std::uint64_t kAckEvery = dds::kDetectionsDepth / 2;
  const bool paced = options_.rate > 0;
  const bool reliable_images = images_ && options_.image_reliability == dds::Reliability::Reliable;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(paced ? 1.0 / options_.rate : 0.0));
  dds::StreamInfo info{options_.stream, 0, 0, 0};
  std::vector<std::string> class_names = options_.classes.names();
  double read_ms = 0, detect_ms = 0, publish_ms = 0;
  const auto start = Clock::now();
  auto next = start;
  std::int64_t last = -1;
  cv::Mat image;
  for (std::int64_t number = 0; !stopping();) {
    if (options_.max_frames > 0 && static_cast<std::int64_t>(summary_.frames) >= options_.max_frames) break;
    if (paced) {
      while (Clock::now() < next && !stopping()) {
        std::this_thread::sleep_for(std::min<Clock::duration>(next - Clock::now(), 100ms));
        pollHealth();
      }
      next += period;
    } else if (summary_.frames > 0 && summary_.frames % kAckEvery == 0 && !waitForAcknowledgments()) {
      break;
    } else if (reliable_images && summary_.frames > 0 && summary_.frames % (dds::kImagesDepth / 2) == 0) {
      // RELIABLE KEEP_LAST 4: unacknowledged images would be replaced; wait every half history.
      while (!stopping() && !images_->waitForAcknowledgments(100ms)) pollHealth();
    }
    auto t = Clock::now();
    const auto frame_started = t;
    try {
      if (!source_.read(image, number)) break;
    } catch (const std::runtime_error& error) {
      // The frames so far are good: end the stream after them, so the tracker ends too.
      summary_.source_error = error.what();
      log_ << "cort-detector: error: " << summary_.source_error << "; ending stream '" << options_.stream << "' after "
           << summary_.frames << " frames\n";
      break;
    }
    read_ms += msSince(t);
    t = Clock::now();
    Frame frame;
    frame.number = number;
    frame.detections = backend_->detect(image);
    detect_ms += msSince(t);
    t = Clock::now();
    info.stamp_ns = dds::stampNs();
    info.width = static_cast<std::uint32_t>(image.cols);
    info.height = static_cast<std::uint32_t>(image.rows);
    // The image first: cort-reid joins it with the detections of the same frame.
    if (images_) {
      const msg::Image picture = vision::toImageMessage(image, options_.stream, number, options_.image_encoding);
      if (!images_->write(picture))
        throw std::runtime_error(images_->describeFailure(picture, options_.stream) + ", image " + std::to_string(number) +
                                 " not published");
      ++summary_.images;
    }
    msg::DetectionFrame message = dds::toDetectionsMessage(frame, info);
    message.class_names(std::move(class_names));
    const bool written = detections_->write(message);
    class_names = std::move(message.class_names());
    if (!written)
      throw std::runtime_error(detections_->describeFailure(message, options_.stream) + ", frame " +
                               std::to_string(number) + " not published");
    publish_ms += msSince(t);
    ++summary_.frames;
    summary_.detections += frame.detections.size();
    last = number;
    health_->addLatency(std::chrono::duration<double, std::micro>(Clock::now() - frame_started).count());
    pollHealth();
    if (options_.progress && source_.frameCount() > 0 && summary_.frames % 100 == 0)
      log_ << "cort-detector: " << summary_.frames << "/" << source_.frameCount() << " frames\n";
  }
  if (!stopping() && last >= 0) endStream(last);
  summary_.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double n = summary_.frames > 0 ? static_cast<double>(summary_.frames) : 1.0;
  summary_.frames_per_second = summary_.seconds > 0 ? static_cast<double>(summary_.frames) / summary_.seconds : 0.0;
  summary_.read_ms = read_ms / n;
  summary_.detect_ms = detect_ms / n;
  summary_.publish_ms = publish_ms / n;
  summary_.interrupted = stopping();
  health_->stop(dds::HealthFigures{summary_.frames, 0, 0, 0});
}

void DetectorNode::endStream(std::int64_t last_frame) {
  if (!waitForAcknowledgments()) return;
  msg::DetectionFrame end;
  end.stream(options_.stream);
  end.frame(last_frame);
  end.stamp_ns(dds::stampNs());
  end.end_of_stream(true);
  if (!detections_->write(end))
    throw std::runtime_error(detections_->describeFailure(end, options_.stream) + ", its end_of_stream not published");
  summary_.ended = waitForAcknowledgments();
  if (images_) {
    msg::Image key;
    key.stream(options_.stream);
    images_->unregisterWhenAcknowledged(key);
  }
}

nlohmann::json toJson(const DetectorSummary& s) {
  return {{"domain", s.domain},         {"stream", s.stream},
          {"frames", s.frames},         {"detections", s.detections},
          {"seconds", s.seconds},       {"frames_per_second", s.frames_per_second},
          {"read_ms", s.read_ms},       {"detect_ms", s.detect_ms},
          {"publish_ms", s.publish_ms}, {"images", s.images},   {"ended", s.ended},
          {"subscribers_matched", s.subscribers_matched}, {"interrupted", s.interrupted},
          {"source_error", s.source_error}};
}

}  // namespace cort::detector
