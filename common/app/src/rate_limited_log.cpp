#include "cort/app/rate_limited_log.hpp"

#include <algorithm>

namespace cort::app {

RateLimitedLog::RateLimitedLog(std::ostream& out, std::string prefix, std::size_t burst, Clock::duration period)
    : out_(out), prefix_(std::move(prefix)), burst_(std::max<std::size_t>(1, burst)),
      period_(std::max<Clock::duration>(Clock::duration(1), period)) {}

RateLimitedLog::Budget& RateLimitedLog::budget(const char* kind, Clock::time_point now) {
  const auto [it, inserted] = budgets_.try_emplace(kind);
  Budget& b = it->second;
  if (inserted) {
    b.tokens = burst_;
    b.refilled = now;
  } else if (now > b.refilled) {
    // One line per period elapsed, up to the burst; the remainder of a period carries over.
    const auto periods = static_cast<std::size_t>((now - b.refilled) / period_);
    if (periods > 0) {
      b.tokens = std::min(burst_, b.tokens + std::min(periods, burst_));
      b.refilled = b.tokens == burst_ ? now : b.refilled + period_ * static_cast<Clock::rep>(periods);
    }
  }
  return b;
}

void RateLimitedLog::write(Budget& b, const std::string& line) {
  out_ << prefix_ << line;
  if (b.held_back > 0) out_ << " (" << b.held_back << " more like it not printed)";
  out_ << "\n";
  out_.flush();
  b.held_back = 0;
}

}  // namespace cort::app
