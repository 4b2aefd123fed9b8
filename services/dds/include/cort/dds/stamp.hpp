#pragma once
// The stamps CORT's messages carry (stamp_ns): nanoseconds of the steady clock, which never
// jumps, so now - stamp is a latency on the same host (docs/dds-interface.md, units).

#include <chrono>
#include <cstdint>

namespace cort::dds {

inline std::int64_t stampNs(std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now()) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

// Microseconds from `stamp_ns` to `now`.
inline double latencyUs(std::int64_t stamp_ns, std::chrono::steady_clock::time_point now) {
  return static_cast<double>(stampNs(now) - stamp_ns) / 1000.0;
}

}  // namespace cort::dds
