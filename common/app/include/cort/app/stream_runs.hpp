#pragma once
// StreamRuns: how many runs each stream name has had, remembered after the stream ends, so that
// its next run is numbered on (cort-tracker's TrackFrame.run, cort-record's OUT/S+2.txt) although
// everything else about the stream is forgotten when it ends.
//
// A stream runs, ends (an end-of-stream message, or its frame number goes back) and may come
// back under the same name. Streams come and go for days, so this remembers at most `capacity`
// ended names, the longest-ended forgotten first: a name forgotten that comes back starts at run
// 0 again. Open streams are not in here (their owner holds their run).

#include <cstddef>
#include <cstdint>
#include <list>
#include <string>
#include <unordered_map>
#include <utility>

namespace cort::app {

class StreamRuns {
 public:
  static constexpr std::size_t kDefaultCapacity = 4096;

  explicit StreamRuns(std::size_t capacity = kDefaultCapacity);

  // A run of `stream` starts: the number of runs it had before (0 for a name never seen or
  // forgotten), which is the new run's number. The name is then no longer remembered here.
  std::uint32_t start(const std::string& stream);
  // `stream` ended after `runs` runs (its last run's number + 1).
  void ended(const std::string& stream, std::uint32_t runs);

  std::size_t size() const { return index_.size(); }

 private:
  using Entry = std::pair<std::string, std::uint32_t>;
  std::size_t capacity_;
  std::list<Entry> order_;  // longest ended first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
};

}  // namespace cort::app
