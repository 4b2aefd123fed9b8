#include "ping_image.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stamp.hpp"
#include "ping_pacing.hpp"

namespace cort::tools {

namespace {
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

double usBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}
}  // namespace

double arrivalRate(std::uint64_t received, Clock::time_point first, Clock::time_point last) {
  const double span = std::chrono::duration<double>(last - first).count();
  return received > 1 && span > 0 ? static_cast<double>(received - 1) / span : 0.0;
}

ImagePingPublisher::ImagePingPublisher(const PingPublisherOptions& options, PingStamps& stamps)
    : options_(options), stamps_(stamps), participant_("cort-ping-pub", options.domain, options.security) {
  writer_ = std::make_unique<ImageWriter>(participant_, kPingImagesTopic, dds::imagesQos(options_.reliability));
}

ImagePingPublisher::~ImagePingPublisher() = default;

void ImagePingPublisher::run() {
  if (!writer_->waitForReaders(1, 20s)) throw std::runtime_error(std::string("the subscriber never matched ") + kPingImagesTopic);
  std::this_thread::sleep_for(300ms);  // matching is seen by each side separately
  const cv::Mat image = pingImage(options_.image.width, options_.image.height);
  app::LatencyHistogram prepare;
  double bytes = 0;
  const bool reliable = options_.reliability == dds::Reliability::Reliable;
  const auto start = Clock::now();
  summary_.sent = pacedWrites(
      options_.warmup, options_.count, options_.rate_hz, reliable, dds::kImagesDepth / 2,
      [&](std::uint64_t i) {
        const auto t0 = Clock::now();
        const msg::Image m =
            vision::toImageMessage(image, "ping", static_cast<std::int64_t>(i), options_.image.encoding, options_.image.jpeg_quality);
        const auto t1 = Clock::now();
        if (i >= options_.warmup) prepare.add(usBetween(t0, t1));
        if (i >= options_.warmup) bytes += static_cast<double>(m.data().size());
        stamps_.set(i, dds::stampNs(Clock::now()));
        if (!writer_->write(m)) throw std::runtime_error("write failed at image " + std::to_string(i));
      },
      [&] { writer_->waitForAcknowledgments(10s); }, [&] { return dds::shutdownRequested(); });
  summary_.send_s = std::chrono::duration<double>(Clock::now() - start).count();
  summary_.prepare = timesOf(prepare);
  summary_.bytes_mean = summary_.sent ? bytes / static_cast<double>(summary_.sent) : 0.0;
}

ImagePingSubscriber::ImagePingSubscriber(const PingSubscriberOptions& options)
    : options_(options), participant_("cort-ping-sub", options.domain, options.security) {
  reader_ = std::make_unique<ImageReader>(participant_, kPingImagesTopic, dds::imagesQos(options_.reliability), 8);
  reader_->setWaitMode(options_.wait_mode);
}

ImagePingSubscriber::~ImagePingSubscriber() = default;

void ImagePingSubscriber::run() {
  app::LatencyHistogram latency, consume;
  Clock::time_point first, last;
  auto waited_since = Clock::now();
  PingReceived& r = summary_;
  while (r.received < options_.count && !dds::shutdownRequested()) {
    auto m = reader_->take(std::chrono::milliseconds(100));
    const auto now = Clock::now();
    if (!m) {
      if (now - waited_since > options_.idle) break;
      continue;
    }
    waited_since = now;
    if (m->frame() < static_cast<std::int64_t>(options_.warmup)) continue;
    latency.add(dds::latencyUs(options_.stamps->get(m->frame()), now));
    try {
      const cv::Mat image = vision::fromImageMessage(*m);
      if (image.cols != options_.image.width || image.rows != options_.image.height) ++r.bad_images;
    } catch (const std::invalid_argument&) {
      ++r.bad_images;
    }
    consume.add(usBetween(now, Clock::now()));
    if (r.received++ == 0) first = now;
    last = now;
  }
  r.p50_us = latency.percentile(50);
  r.p99_us = latency.percentile(99);
  r.max_us = latency.max();
  r.mean_us = latency.mean();
  r.consume = timesOf(consume);
  r.arrival_fps = arrivalRate(r.received, first, last);
}

}  // namespace cort::tools
