#include "tracking_clock.hpp"

#include <cmath>
#include <limits>

namespace cort::service {

std::int64_t TrackingClock::steps(std::int64_t previous_number, std::int64_t previous_stamp_ns, std::int64_t number,
                                  std::int64_t stamp_ns, float frame_rate) {
  if (frame_rate > 0.0f && std::isfinite(frame_rate) && stamp_ns > previous_stamp_ns) {
    // stamp_ns > previous_stamp_ns: the difference fits in 64 unsigned bits.
    const double elapsed_ns =
        static_cast<double>(static_cast<std::uint64_t>(stamp_ns) - static_cast<std::uint64_t>(previous_stamp_ns));
    const double frames = std::round(elapsed_ns * static_cast<double>(frame_rate) / 1e9);
    if (!(frames < static_cast<double>(kMaxStep))) return kMaxStep;
    return frames < 1.0 ? 1 : static_cast<std::int64_t>(frames);
  }
  if (number <= previous_number) return 1;  // not a continuation; restarts() says so first
  const std::uint64_t diff = static_cast<std::uint64_t>(number) - static_cast<std::uint64_t>(previous_number);
  return diff >= static_cast<std::uint64_t>(kMaxStep) ? kMaxStep : static_cast<std::int64_t>(diff);
}

std::int64_t TrackingClock::advance(std::int64_t number, std::int64_t stamp_ns, float frame_rate) {
  if (!started_) {
    started_ = true;
    clock_ = number;
  } else {
    const std::int64_t step = steps(last_number_, last_stamp_ns_, number, stamp_ns, frame_rate);
    constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
    clock_ = clock_ > kMax - step ? kMax : clock_ + step;
  }
  last_number_ = number;
  last_stamp_ns_ = stamp_ns;
  return clock_;
}

}  // namespace cort::service
