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

std::string FailoverLog::where(std::int64_t frame) const {
  return "group " + group_ + ", stream '" + stream_ + "', frame " + std::to_string(frame);
}

void FailoverLog::onFailover(std::int64_t frame, const std::string& reason) {
  const auto n = ++stats_.failovers;
  const std::size_t later = std::exchange(later_, 0);
  // With recovery, the next line says what became of the tracks.
  stats_.print("cort-tracker: failover #" + std::to_string(n) + ": " + where(frame) + ": " + reason +
               "; solving it locally from this frame" +
               (recovery_ == Recovery::Off ? " (the group's tracks restart empty)" : "") +
               (later > 0 ? "; " + std::to_string(later) + " later frames in flight are solved here too, in order"
                          : std::string()));
}

void FailoverLog::onHandBack(std::int64_t frame) {
  ++stats_.handbacks;
  if (recovery_ == Recovery::Off) printHandBack(frame, false);  // else onStateHandedBack prints it
}

void FailoverLog::onStateHandedBack(std::int64_t frame, bool carried) { printHandBack(frame, carried); }

void FailoverLog::printHandBack(std::int64_t frame, bool carried) {
  stats_.print("cort-tracker: hand-back #" + std::to_string(stats_.handbacks.load()) + ": " + where(frame) +
               ": a remote solver is back; it solves the group from this frame" +
               (carried ? " and goes on with its tracks" : " (tracks restart empty)"));
}

void FailoverLog::onStateRecovered(std::int64_t frame, std::int64_t state_frame, std::size_t replayed) {
  ++stats_.state_recoveries;
  stats_.print("cort-tracker: state recovered: " + where(frame) + ": from the solver's state after frame " +
               std::to_string(state_frame) + " and " + std::to_string(replayed) +
               " frames stepped again; tracks and ids continue");
}

void FailoverLog::onNothingToRecover(std::int64_t frame) {
  ++stats_.state_recoveries;
  stats_.print("cort-tracker: state recovered: " + where(frame) + ": no live track to carry over");
}

void FailoverLog::onStateLost(std::int64_t frame, const std::string& reason) {
  ++stats_.state_losses;
  stats_.print("cort-tracker: state lost: " + where(frame) + ": " + reason +
               "; the group's tracks restart empty (new ids)");
}

}  // namespace cort::service
