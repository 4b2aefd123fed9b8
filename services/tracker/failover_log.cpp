#include "failover_log.hpp"

#include <iostream>

namespace cort::service {

void RemoteStats::print(const std::string& line) {
  std::lock_guard<std::mutex> lock(log_mutex);
  std::ostream& out = log != nullptr ? *log : std::cerr;
  out << line << "\n";
  out.flush();
}

void RemoteStats::raise(std::atomic<std::uint64_t>& peak, std::uint64_t value) {
  std::uint64_t seen = peak.load();
  while (value > seen && !peak.compare_exchange_weak(seen, value)) {
  }
}

void FailoverLog::onFailoverInFlight(std::int64_t, std::size_t later) {
  later_ = later;
  RemoteStats::raise(stats_.failover_in_flight, later);
}

void FailoverLog::onFailover(std::int64_t frame, const std::string& reason) {
  const auto n = ++stats_.failovers;
  const std::size_t later = std::exchange(later_, 0);
  stats_.print("cort-tracker: failover #" + std::to_string(n) + ": group " + group_ + ", stream '" + stream_ +
               "', frame " + std::to_string(frame) + ": " + reason +
               "; solving it locally from this frame (the group's tracks restart empty)" +
               (later > 0 ? "; " + std::to_string(later) + " later frames in flight are solved here too, in order"
                          : std::string()));
}

void FailoverLog::onHandBack(std::int64_t frame) {
  const auto n = ++stats_.handbacks;
  stats_.print("cort-tracker: hand-back #" + std::to_string(n) + ": group " + group_ + ", stream '" + stream_ +
               "', frame " + std::to_string(frame) +
               ": a remote solver is back; it solves the group from this frame (tracks restart empty)");
}

}  // namespace cort::service
