#include "cort/app/option_checks.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>

namespace cort::app {

namespace {

// "%.15g": bounds as people write them (1000000, not "1e+06" or "0.000000").
std::string readable(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  return buffer;
}

CLI::Validator numberThat(std::function<bool(double)> accept, const std::string& requirement) {
  return CLI::Validator(
      [accept, requirement](std::string& input) -> std::string {
        double value = 0.0;
        if (CLI::detail::lexical_cast(input, value) && std::isfinite(value) && accept(value)) return {};
        return "'" + input + "' is not " + requirement;
      },
      "");
}

}  // namespace

CLI::Validator numberIn(double low, double high) {
  return numberThat([=](double v) { return v >= low && v <= high; },
                    "a number in [" + readable(low) + ", " + readable(high) + "]");
}

CLI::Validator positiveNumber(double high) {
  const bool bounded = high < std::numeric_limits<double>::max();
  return numberThat([=](double v) { return v > 0.0 && v <= high; },
                    bounded ? "a number in (0, " + readable(high) + "]" : std::string("a positive number"));
}

CLI::Validator nonNegativeNumber(double high) {
  const bool bounded = high < std::numeric_limits<double>::max();
  return numberThat([=](double v) { return v >= 0.0 && v <= high; },
                    bounded ? "a number in [0, " + readable(high) + "]" : std::string("a number >= 0"));
}

CLI::Validator wholeNumber(std::uint64_t high) {
  const bool bounded = high < std::numeric_limits<std::uint64_t>::max();
  const std::string requirement =
      bounded ? "a whole number in [0, " + std::to_string(high) + "]" : std::string("a whole number >= 0");
  return CLI::Validator(
      [high, requirement](std::string& input) -> std::string {
        std::uint64_t value = 0;
        const char* end = input.data() + input.size();
        const auto [ptr, error] = std::from_chars(input.data(), end, value);
        // from_chars takes digits only: no sign, no space, no exponent.
        if (!input.empty() && error == std::errc() && ptr == end && value <= high) return {};
        return "'" + input + "' is not " + requirement;
      },
      "");
}

CLI::Validator seconds() { return nonNegativeNumber(kMaxSeconds); }

std::chrono::milliseconds toMilliseconds(double seconds) {
  if (!(seconds >= 0.0 && seconds <= kMaxSeconds))
    throw std::invalid_argument("toMilliseconds: " + readable(seconds) + " s is not in [0, " + readable(kMaxSeconds) +
                                "]");
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

}  // namespace cort::app
