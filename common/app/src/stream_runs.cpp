#include "cort/app/stream_runs.hpp"

#include <algorithm>

namespace cort::app {

StreamRuns::StreamRuns(std::size_t capacity) : capacity_(std::max<std::size_t>(1, capacity)) {}

std::uint32_t StreamRuns::start(const std::string& stream) {
  const auto it = index_.find(stream);
  if (it == index_.end()) return 0;
  const std::uint32_t runs = it->second->second;
  order_.erase(it->second);
  index_.erase(it);
  return runs;
}

void StreamRuns::ended(const std::string& stream, std::uint32_t runs) {
  const auto it = index_.find(stream);
  if (it != index_.end()) {
    order_.erase(it->second);
    index_.erase(it);
  }
  order_.emplace_back(stream, runs);
  index_.emplace(stream, std::prev(order_.end()));
  while (index_.size() > capacity_) {
    index_.erase(order_.front().first);
    order_.pop_front();
  }
}

}  // namespace cort::app
