#pragma once
// Samples a Reader refused: they did not deserialize or did not fit their type (guarded_type.hpp),
// so Fast DDS dropped them before the Reader's queue. Every Reader counts them (Reader::refused())
// and hands a SampleRefusal report to its Participant, which prints it or passes it to the
// handler its owner set: for the 1st, 2nd, 4th, 8th... refusal of the endpoint, so that a flood
// of bad samples writes a few dozen lines at most (the count is in every summary).

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

namespace cort::dds {

struct SampleRefusal {
  std::string topic;
  std::uint64_t count = 0;  // refused by this endpoint so far, this one included
  std::string reason;       // what was wrong with the latest, e.g. "stream is 300 bytes, longer than its bound of 80 (...)"

  // "cort/detections: refused a sample: <reason>; 1 refused so far (reported at 1, 2, 4, 8, ...)"
  std::string message() const;
};

namespace detail {

// One Reader's count, and which refusals to report. Lock-free.
class SampleRefusalCounter {
 public:
  // `n` more refused, the last for `reason`: the report to hand on when the count passed a power
  // of two, else nothing.
  std::optional<SampleRefusal> add(std::uint64_t n, std::string reason, const std::string& topic);
  std::uint64_t count() const { return count_.load(); }

 private:
  std::atomic<std::uint64_t> count_{0};
};

}  // namespace detail

}  // namespace cort::dds
