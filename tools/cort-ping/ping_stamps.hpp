#pragma once
// PingStamps: the publisher's write time of each message, shared with the forked subscriber
// process. cort::msg::Image carries no stamp (cort.idl), so cort-ping --payload image writes
// message i's steady-clock time here just before writing it, and the subscriber reads it back
// by the message's frame number. The array is an anonymous shared mapping made before the fork:
// it is the same memory in both processes, and CLOCK_MONOTONIC is the same clock.

#include <atomic>
#include <cstdint>

namespace cort::tools {

class PingStamps {
 public:
  // Throws std::runtime_error when the mapping cannot be made.
  explicit PingStamps(std::uint64_t count);
  ~PingStamps();
  PingStamps(const PingStamps&) = delete;
  PingStamps& operator=(const PingStamps&) = delete;

  void set(std::uint64_t index, std::int64_t stamp_ns);
  // 0 for an index out of range or not yet set.
  std::int64_t get(std::int64_t index) const;

 private:
  static_assert(std::atomic<std::int64_t>::is_always_lock_free, "shared between processes");
  std::atomic<std::int64_t>* stamps_ = nullptr;
  std::uint64_t count_ = 0;
};

}  // namespace cort::tools
