#include "ping_publisher.hpp"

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

}  // namespace

PingPublisher::PingPublisher(const PingPublisherOptions& options)
    : options_(options), participant_("cort-ping-pub", options.domain, options.security) {
  writer_ = std::make_unique<DetectionsWriter>(participant_, "cort/ping", dds::detectionsQos(options_.reliability));
}

PingPublisher::~PingPublisher() = default;

bool PingPublisher::stopping() const { return stop_ || dds::shutdownRequested(); }

void PingPublisher::run() {
  if (!writer_->waitForReaders(1, 20s)) throw std::runtime_error("the subscriber never matched cort/ping");
  std::this_thread::sleep_for(300ms);  // matching is seen by each side separately
  msg::DetectionFrame m;
  m.stream("ping");
  m.width(1242);
  m.height(375);
  m.detections().resize(static_cast<std::size_t>(options_.detections));
  for (int i = 0; i < options_.detections; ++i) {
    auto& d = m.detections()[static_cast<std::size_t>(i)];
    d.class_id(i % 3);
    d.score(0.9f);
    d.box().x1(10.0 * i);
    d.box().y1(20.0);
    d.box().x2(10.0 * i + 40.0);
    d.box().y2(120.0);
  }
  const bool reliable = options_.reliability == dds::Reliability::Reliable;
  const auto start = Clock::now();
  summary_.sent = pacedWrites(
      options_.warmup, options_.count, options_.rate_hz, reliable, dds::kDetectionsDepth / 2,
      [&](std::uint64_t i) {
        m.frame(static_cast<std::int64_t>(i));
        m.stamp_ns(dds::stampNs());
        if (!writer_->write(m)) throw std::runtime_error("write failed at message " + std::to_string(i));
      },
      [&] { writer_->waitForAcknowledgments(10s); }, [&] { return stopping(); });
  summary_.send_s = std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace cort::tools
