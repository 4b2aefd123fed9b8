#include "cort/app/stream_limits.hpp"

#include <cstdio>

#include <CLI/CLI.hpp>

#include "cort/app/option_checks.hpp"

namespace cort::app {

namespace {
// --stream-timeout at most a week (the shared checks refuse NaN, infinity and negatives).
constexpr double kMaxStreamTimeoutS = 604800;
}  // namespace

std::chrono::steady_clock::duration StreamLimits::idleTimeout() const {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(idle_timeout_s));
}

void addMaxStreamsOption(CLI::App& app, StreamLimits& limits, const std::string& what) {
  app.add_option("--max-streams", limits.max_streams, "Streams held at once; " + what)
      ->type_name("N")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, StreamLimits::kMaxMaxStreams));
}

void addStreamLimitOptions(CLI::App& app, StreamLimits& limits, const std::string& expiry) {
  addMaxStreamsOption(app, limits, "a stream beyond is refused (counted, logged with its name)");
  app.add_option("--stream-timeout", limits.idle_timeout_s,
                 "A stream with no message for S seconds expires: " + expiry + "; 0 = never")
      ->type_name("S")
      ->capture_default_str()
      ->check(nonNegativeNumber(kMaxStreamTimeoutS));
}

std::string formatSeconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds);
  return text;
}

RecentNames::RecentNames(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}

bool RecentNames::insert(const std::string& name) {
  if (index_.count(name) != 0) return false;
  order_.push_back(name);
  index_.emplace(name, std::prev(order_.end()));
  while (index_.size() > capacity_) {
    index_.erase(order_.front());
    order_.pop_front();
  }
  return true;
}

void RecentNames::erase(const std::string& name) {
  const auto it = index_.find(name);
  if (it == index_.end()) return;
  order_.erase(it->second);
  index_.erase(it);
}

}  // namespace cort::app
