#pragma once
// The stamps CORT's messages carry (stamp_ns): nanoseconds of the steady clock, which never
// jumps, so now - stamp is a latency on the same host (docs/dds-interface.md, units).

#include <chrono>
#include <cstdint>

namespace cort::dds {

inline std::int64_t stampNs(std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now()) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

// Microseconds from `stamp_ns` to `now`. In doubles: a received stamp is any int64, and the
// difference of two (INT64_MIN from a hostile publisher) would overflow; steady-clock stamps
// (below 2^53 ns, 104 days of uptime) convert exactly.
inline double latencyUs(std::int64_t stamp_ns, std::chrono::steady_clock::time_point now) {
  return (static_cast<double>(stampNs(now)) - static_cast<double>(stamp_ns)) / 1000.0;
}

}  // namespace cort::dds
