#include "ping_subscriber.hpp"

#include "cort/app/latency_histogram.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stamp.hpp"

namespace cort::tools {

namespace {
using Clock = std::chrono::steady_clock;
}

PingSubscriber::PingSubscriber(const PingSubscriberOptions& options)
    : options_(options), participant_("cort-ping-sub", options.domain, options.security) {
  reader_ = std::make_unique<DetectionsReader>(participant_, "cort/ping", dds::detectionsQos(options_.reliability), 1u << 16);
  reader_->setWaitMode(options_.wait_mode);
}

PingSubscriber::~PingSubscriber() = default;

void PingSubscriber::run() {
  app::LatencyHistogram latency, dds_hop, handoff;
  Clock::time_point first, last;
  auto waited_since = Clock::now();
  PingReceived& r = summary_;
  while (r.received < options_.count && !stop_ && !dds::shutdownRequested()) {
    auto m = reader_->takeReceived(std::chrono::milliseconds(100));
    const auto now = Clock::now();
    if (!m) {
      if (now - waited_since > options_.idle) break;
      continue;
    }
    waited_since = now;
    if (m->sample.frame() < static_cast<std::int64_t>(options_.warmup)) continue;
    latency.add(dds::latencyUs(m->sample.stamp_ns(), now));
    dds_hop.add(dds::latencyUs(m->sample.stamp_ns(), m->taken));
    handoff.add(std::chrono::duration<double, std::micro>(now - m->taken).count());
    if (r.received++ == 0) first = now;
    last = now;
  }
  r.p50_us = latency.percentile(50);
  r.p99_us = latency.percentile(99);
  r.max_us = latency.max();
  r.mean_us = latency.mean();
  r.dds_hop = timesOf(dds_hop);
  r.handoff = timesOf(handoff);
  const double span = std::chrono::duration<double>(last - first).count();
  r.arrival_fps = r.received > 1 && span > 0 ? static_cast<double>(r.received - 1) / span : 0.0;
}

}  // namespace cort::tools
