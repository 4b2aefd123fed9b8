#pragma once
// The pace of every cort-ping publisher: message i is written by write(i) at rate_hz, or with
// rate 0 as fast as RELIABLE flow control allows: an acknowledgment wait (waitAcks) every
// `ack_every` writes (half the history, as cort-replay --max-speed does), so the writer never
// overruns a KEEP_ALL reader's history. `warmup` messages come first (indices 0..warmup-1, not
// measured by the subscribers): the first large messages after matching are slow while memory is
// touched for the first time (the SHM segment's pages, the reader's sample pool). After them the
// writer waits for their acknowledgments (when reliable) and the pace starts afresh.

#include <chrono>
#include <cstdint>
#include <thread>

namespace cort::tools {

// Returns the measured writes made (fewer than count when stopping() turned true).
template <class Write, class WaitAcks, class Stopping>
std::uint64_t pacedWrites(std::uint64_t warmup, std::uint64_t count, double rate_hz, bool reliable, std::uint64_t ack_every,
                          Write write, WaitAcks waitAcks, Stopping stopping) {
  using Clock = std::chrono::steady_clock;
  const auto period = rate_hz > 0 ? std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz))
                                  : Clock::duration::zero();
  auto next = Clock::now();
  std::uint64_t i = 0;
  for (; i < warmup + count && !stopping(); ++i) {
    if (i == warmup && warmup > 0) {
      if (reliable) waitAcks();
      next = Clock::now();
    }
    if (rate_hz > 0) {
      std::this_thread::sleep_until(next);
      next += period;
    } else if (reliable && i > 0 && ack_every > 0 && i % ack_every == 0) {
      waitAcks();
    }
    write(i);
  }
  if (reliable) waitAcks();
  return i > warmup ? i - warmup : 0;
}

}  // namespace cort::tools
