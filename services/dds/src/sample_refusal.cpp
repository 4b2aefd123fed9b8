#include "cort/dds/sample_refusal.hpp"

#include <utility>

namespace cort::dds {

std::string SampleRefusal::message() const {
  return topic + ": refused a sample: " + reason + "; " + std::to_string(count) +
         " refused so far (reported at 1, 2, 4, 8, ...)";
}

namespace detail {

std::optional<SampleRefusal> SampleRefusalCounter::add(std::uint64_t n, std::string reason, const std::string& topic) {
  if (n == 0) return std::nullopt;
  const std::uint64_t before = count_.fetch_add(n);
  const std::uint64_t after = before + n;
  // Reported when a power of two lies in (before, after]: when `after`'s highest bit is above
  // `before`.
  const auto highest = [](std::uint64_t v) {
    std::uint64_t bit = 1;
    while (v >>= 1) bit <<= 1;
    return bit;
  };
  if (highest(after) <= before) return std::nullopt;
  return SampleRefusal{topic, after, std::move(reason)};
}

}  // namespace detail

}  // namespace cort::dds
