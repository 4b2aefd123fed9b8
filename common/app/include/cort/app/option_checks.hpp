#pragma once
// The checks of numeric command-line options, shared by every tool so a number means the same
// everywhere: finite, in its range, and convertible without overflow. CLI11's own
// NonNegativeNumber, PositiveNumber and Range let NaN through (every comparison with NaN is
// false), and the first two infinity as well: `--idle-timeout nan` never timed out and
// `--speed inf` printed "-2147483648 Hz". Messages are in the option's terms:
//   "--speed: 'inf' is not a number in (0, 1000000]"
//
//   app.add_option("--idle-timeout", s, "...")->check(app::seconds());
//   options.idle = app::toMilliseconds(s);

#include <chrono>
#include <cstdint>
#include <limits>

namespace CLI {
class Validator;  // <CLI/CLI.hpp>, which every tool's main() includes
}

namespace cort::app {

// The longest wait or timeout any option takes, in seconds (11.6 days): far beyond any use, and
// small enough that every std::chrono conversion of it is exact and cannot overflow.
inline constexpr double kMaxSeconds = 1e6;

// A finite number in [low, high] ("a number in [0, 1]").
CLI::Validator numberIn(double low, double high);
// A finite number in (0, high]; without `high`, any finite positive number ("a positive number").
CLI::Validator positiveNumber(double high = std::numeric_limits<double>::max());
// A finite number in [0, high]; without `high`, any finite number >= 0 ("a number >= 0").
CLI::Validator nonNegativeNumber(double high = std::numeric_limits<double>::max());
// A whole number in [0, high] in decimal digits, for unsigned options: CLI11 reads "-1" into an
// unsigned option as 2^64 - 1, and a number too large for it as its largest value.
CLI::Validator wholeNumber(std::uint64_t high = std::numeric_limits<std::uint64_t>::max());
// Seconds of a wait or timeout: a number in [0, kMaxSeconds].
CLI::Validator seconds();

// `seconds` (checked by seconds()) in whole milliseconds, rounded down.
std::chrono::milliseconds toMilliseconds(double seconds);

}  // namespace cort::app
