#pragma once
// HealthTable: what cort-status knows of the processes publishing on cort/health, without DDS
// (health_monitor.hpp feeds it; unit-tested alone).
//
// Every sample may come from a hostile peer: a report is checked whole (healthProblem) before it
// changes anything, and a refused one is counted with its reason (shown under the table). The
// table holds at most `max_processes` processes: a new one beyond evicts the longest-gone row,
// or, when every row is live, is refused and counted. Rows gone for kForgetAfterSeconds are
// forgotten. So memory is bounded whatever peers send.
//
// A process is gone when its writer lost liveliness, when it unregistered without saying it
// stops (stopped when it did: HEALTH_STOPPING then the unregistration), or when no sample came
// for kMissedPeriods of its own period. Ages are measured on this host's clock from the moment a
// sample arrived (a stamp is the publisher's steady clock, comparable only with its own); frames
// per second come from two consecutive samples of one writer, on the publisher's stamps.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace cort::status {

using Clock = std::chrono::steady_clock;

// One received Health sample, as plain values (idl/cort.idl Health).
struct HealthReport {
  std::string process;  // "<host>:<pid>:<program>"
  std::string program;
  std::string host;
  std::int64_t state = 0;  // 0 starting, 1 running, 2 stopping (the IDL enum's values)
  std::int64_t stamp_ns = 0;
  double uptime_s = 0.0;
  double period_s = 0.0;
  std::uint64_t frames = 0, dropped = 0, lost = 0, invalid = 0;
  std::uint32_t latency_frames = 0;
  double latency_p50_us = 0.0, latency_p99_us = 0.0;
};

// Why `report` is refused ("<field> ..."), or "" when it is acceptable: a process id that is
// empty, longer than 255 bytes, holds a control character or does not end with ":<program>"; a
// program name not 1 to 64 of [A-Za-z0-9._-]; a host longer than 255 bytes or with a control
// character; a state outside 0..2; a negative stamp; an uptime, period or percentile that is NaN,
// infinite or negative; a period above an hour or zero; p50 above p99.
std::string healthProblem(const HealthReport& report);

enum class ProcessState { Starting, Running, Stopping, Stopped, Gone };
const char* stateName(ProcessState state);  // "starting", ..., "gone"

struct HealthRow {
  std::string process, program, host;
  ProcessState state = ProcessState::Starting;
  double age_s = 0.0;  // since its last sample arrived
  double uptime_s = 0.0;
  std::uint64_t frames = 0;
  double frames_per_s = 0.0;  // between its last two samples; 0 with one
  std::uint64_t dropped = 0, lost = 0, invalid = 0;
  std::uint32_t latency_frames = 0;
  double latency_p50_us = 0.0, latency_p99_us = 0.0;
};

class HealthTable {
 public:
  static constexpr double kMissedPeriods = 3.0;
  static constexpr double kForgetAfterSeconds = 60.0;
  static constexpr std::size_t kDefaultMaxProcesses = 256;

  explicit HealthTable(std::size_t max_processes = kDefaultMaxProcesses);

  // `writer`: an opaque id of the DDS writer it came from. Returns "" when the report was taken,
  // else why it was refused (also counted): healthProblem, frames going back for the same
  // writer, or a new process when the table is full of live ones.
  std::string accept(const HealthReport& report, const std::string& writer, Clock::time_point now);
  // A sample refused before it got here (it did not deserialize or fit its type).
  void refuse(std::uint64_t count, const std::string& reason);
  // The writer's instance was unregistered or disposed (`unregistered`), or it lost liveliness.
  void writerGone(const std::string& writer, bool unregistered, Clock::time_point now);
  // The writer regained liveliness (a process that was only slow comes back).
  void writerAlive(const std::string& writer);

  // Every process held, by program then process id, with its state at `now`. Forgets rows gone
  // for kForgetAfterSeconds.
  std::vector<HealthRow> rows(Clock::time_point now);

  std::uint64_t refused() const { return refused_; }
  const std::string& lastRefusal() const { return last_refusal_; }
  std::size_t maxProcesses() const { return max_processes_; }

 private:
  struct Entry {
    HealthReport last;
    std::string writer;
    Clock::time_point received;
    double frames_per_s = 0.0;
    bool unregistered = false;  // its instance was unregistered (stopped when it said so)
    bool not_alive = false;     // its writer lost liveliness
    Clock::time_point gone_since{};
  };
  bool isGone(const Entry& e, Clock::time_point now) const;
  ProcessState stateOf(const Entry& e, Clock::time_point now) const;
  std::string refuseWith(std::string reason);

  std::size_t max_processes_;
  std::map<std::string, Entry> entries_;  // by process id
  std::uint64_t refused_ = 0;
  std::string last_refusal_;
};

// The table as text, like top: a header line, one line per row, and a line of refusals when
// there were any.
std::string formatTable(const std::vector<HealthRow>& rows, const HealthTable& table);
// {"processes": [{"program", "process", "host", "state", "age_s", "uptime_s", "frames",
//  "frames_per_s", "dropped", "lost", "invalid", "latency_frames", "latency_p50_us",
//  "latency_p99_us"}...], "refused": N, "last_refusal": "...", "max_processes": N}
nlohmann::json toJson(const std::vector<HealthRow>& rows, const HealthTable& table);

}  // namespace cort::status
