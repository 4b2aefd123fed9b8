#include "failover_log.hpp"

#include <iostream>

namespace cort::service {

void RemoteStats::print(const std::string& line) {
  std::lock_guard<std::mutex> lock(log_mutex);
  std::ostream& out = log != nullptr ? *log : std::cerr;
  out << line << "\n";
  out.flush();
}

void FailoverLog::onFailover(std::int64_t frame, const std::string& reason) {
  const auto n = ++stats_.failovers;
  stats_.print("cort-tracker: failover #" + std::to_string(n) + ": group " + group_ + ", stream '" + stream_ +
               "', frame " + std::to_string(frame) + ": " + reason +
               "; solving it locally from this frame (the group's tracks restart empty)");
}

void FailoverLog::onHandBack(std::int64_t frame) {
  const auto n = ++stats_.handbacks;
  stats_.print("cort-tracker: hand-back #" + std::to_string(n) + ": group " + group_ + ", stream '" + stream_ +
               "', frame " + std::to_string(frame) +
               ": a remote solver is back; it solves the group from this frame (tracks restart empty)");
}

}  // namespace cort::service
