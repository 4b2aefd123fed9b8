#pragma once
// StreamLimits: how many streams a DDS process (cort-tracker, cort-solver, cort-record) holds
// state for at once, and when a stream that stopped sending expires. Every process holds a
// stream's state (a Tracker, a ClassSolver, an open file) from its first message until the
// stream ends (end_of_stream) or has been idle for `idle_timeout_s`; then the state is freed and
// its DDS instances are unregistered. A stream that would be one more than `max_streams` is
// refused: its messages are counted and logged (naming the stream), and the streams held go on.
// So memory is bounded by max_streams, whatever a publisher sends, and streams that stop without
// saying so are reclaimed.
//
//   --max-streams N     streams held at once (default 256; DDS endpoints take their instance
//                       limits from it: cort/dds qos.hpp)
//   --stream-timeout S  a stream with no message for S seconds expires (0 = never)
//
// RecentNames counts distinct refused names in bounded memory.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <list>
#include <string>
#include <unordered_map>

namespace CLI {
class App;
}

namespace cort::app {

struct StreamLimits {
  static constexpr std::size_t kDefaultMaxStreams = 256;
  static constexpr std::size_t kMaxMaxStreams = 100000;  // the option's range

  std::size_t max_streams = kDefaultMaxStreams;
  double idle_timeout_s = 10.0;  // 0: streams never expire

  bool expires() const { return idle_timeout_s > 0; }
  std::chrono::steady_clock::duration idleTimeout() const;
};

// Adds --max-streams and --stream-timeout (default: limits' values), with `expiry` saying what
// expiring means for this tool ("its run ends as with end_of_stream").
void addStreamLimitOptions(CLI::App& app, StreamLimits& limits, const std::string& expiry);
// --max-streams alone (a publisher: `what` a stream beyond the limit meets).
void addMaxStreamsOption(CLI::App& app, StreamLimits& limits, const std::string& what);

// Seconds for a log line: "10", "0.5".
std::string formatSeconds(double seconds);

// Names seen, the last `capacity` of them: insert() is true for a name not among them.
class RecentNames {
 public:
  explicit RecentNames(std::size_t capacity = 4096);
  bool insert(const std::string& name);
  bool contains(const std::string& name) const { return index_.count(name) != 0; }
  void erase(const std::string& name);
  std::size_t size() const { return index_.size(); }

 private:
  std::size_t capacity_;
  std::list<std::string> order_;  // oldest first
  std::unordered_map<std::string, std::list<std::string>::iterator> index_;
};

}  // namespace cort::app
