#include "cort/dds/health.hpp"

#include <algorithm>
#include <stdexcept>

#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/stamp.hpp"
#include "cort/dds/tracker_configuration.hpp"

namespace cort::dds {

namespace {

bool isProgramName(const std::string& name) {
  if (name.empty() || name.size() > kMaxProgramName) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
  });
}

}  // namespace

HealthPublisher::HealthPublisher(Participant& participant, const std::string& program, double period_s)
    : process_(::cort::dds::processId() + ":" + program), started_(Clock::now()), next_(started_) {
  if (!isProgramName(program))
    throw std::invalid_argument(std::string(topic::kHealth) + ": program '" + printable(program) +
                                "' is not 1 to 64 of [A-Za-z0-9._-]");
  checkProcessKey(process_, "process");  // not truncated by the bounded key
  if (!(period_s > 0.0)) return;  // off (0), and NaN too
  period_ = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(period_s));
  writer_ = std::make_unique<HealthWriter>(participant, topic::kHealth, healthQos().withMaxStreams(1));
  sample_.process(process_);
  sample_.program(program);
  sample_.host(::cort::dds::hostName());
  sample_.period_s(period_s);
  publish(msg::HEALTH_STARTING, HealthFigures{}, started_);
}

HealthPublisher::~HealthPublisher() { stop(last_); }

void HealthPublisher::publish(msg::HealthState state, const HealthFigures& figures, Clock::time_point now) {
  last_ = figures;
  sample_.state(state);
  sample_.stamp_ns(stampNs(now));
  sample_.uptime_s(std::chrono::duration<double>(now - started_).count());
  sample_.frames(figures.frames);
  sample_.dropped(figures.dropped);
  sample_.lost(figures.lost);
  sample_.invalid(figures.invalid);
  const std::uint64_t n = latency_.count();
  sample_.latency_frames(static_cast<std::uint32_t>(std::min<std::uint64_t>(n, UINT32_MAX)));
  sample_.latency_p50_us(static_cast<float>(latency_.percentile(50.0)));
  sample_.latency_p99_us(static_cast<float>(latency_.percentile(99.0)));
  latency_.clear();
  if (!writer_->write(sample_)) ++publish_failures_;
  // The next one a period after this one, or a period from now when the loop came late (no burst
  // to catch up).
  next_ += period_;
  if (next_ <= now) next_ = now + period_;
}

void HealthPublisher::stop(const HealthFigures& figures, std::chrono::milliseconds ack_timeout) {
  if (!writer_) return;
  publish(msg::HEALTH_STOPPING, figures, Clock::now());
  (void)writer_->get().unregister_instance(&sample_, eprosima::fastrtps::rtps::InstanceHandle_t());
  if (writer_->matchedReaders() > 0) (void)writer_->waitForAcknowledgments(ack_timeout);
  writer_.reset();
}

}  // namespace cort::dds
