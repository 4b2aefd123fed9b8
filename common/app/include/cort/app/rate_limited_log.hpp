#pragma once
// RateLimitedLog: warning and error lines that a flood of bad input cannot turn into a flood of
// log lines. Every refusal is counted by its owner; this decides which refusals are also printed.
//
// Each kind of line (a short name: "refused_stream", "duplicate_frame", ...) has a budget of
// `burst` lines, refilled at one line per `period`. A line over budget is not printed, only
// counted here, and the kind's next printed line says how many of its lines were held back:
//     cort-tracker: refused: cort/detections stream 'cam9' frame 4: ... (37 more like it not printed)
// So a kind prints at most burst + (elapsed / period) lines, and nothing of a kind is lost
// without a trace: its counter (the owner's) and the "not printed" tally say what happened.
// Building a line costs: print() takes a function that builds it only when it will be printed.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <utility>

namespace cort::app {

class RateLimitedLog {
 public:
  using Clock = std::chrono::steady_clock;

  // `prefix` starts every line ("cort-tracker: "). `out` must outlive the log.
  explicit RateLimitedLog(std::ostream& out, std::string prefix, std::size_t burst = 20,
                          Clock::duration period = std::chrono::seconds(1));

  // Prints prefix + make_line() + "\n" (and the held-back tally) when `kind` has budget left at
  // `now`; returns whether it printed. `kind` must be a string literal or outlive the log.
  template <class MakeLine>
  bool print(const char* kind, MakeLine&& make_line, Clock::time_point now = Clock::now()) {
    Budget& b = budget(kind, now);
    if (b.tokens == 0) {
      ++b.held_back;
      ++held_back_;
      return false;
    }
    --b.tokens;
    write(b, std::forward<MakeLine>(make_line)());
    return true;
  }

  // Lines held back so far, over every kind.
  std::uint64_t heldBack() const { return held_back_; }

 private:
  struct Budget {
    std::size_t tokens = 0;
    Clock::time_point refilled;
    std::uint64_t held_back = 0;  // since the kind's last printed line
  };
  Budget& budget(const char* kind, Clock::time_point now);
  void write(Budget& b, const std::string& line);

  std::ostream& out_;
  std::string prefix_;
  std::size_t burst_;
  Clock::duration period_;
  std::map<std::string, Budget> budgets_;  // by kind: a handful
  std::uint64_t held_back_ = 0;
};

}  // namespace cort::app
