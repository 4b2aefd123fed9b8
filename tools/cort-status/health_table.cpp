#include "cort-status/health_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>

#include <nlohmann/json.hpp>

namespace cort::status {

namespace {

constexpr std::size_t kMaxProcessId = 255;
constexpr std::size_t kMaxProgram = 64;
constexpr std::size_t kMaxHost = 255;
constexpr double kMaxPeriod = 3600.0;

bool hasControl(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 32 || u == 127;
  });
}

bool isProgramChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
}

// "NaN", "infinite", "negative" or "".
std::string numberProblem(double v) {
  if (std::isnan(v)) return "is NaN";
  if (std::isinf(v)) return "is infinite";
  if (v < 0.0) return "is negative";
  return {};
}

// `text` for a line: control characters as '?', at most `max` bytes, then "...".
std::string shown(const std::string& text, std::size_t max) {
  std::string out = text.substr(0, max);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) == 127) c = '?';
  if (text.size() > max) out += "...";
  return out;
}

}  // namespace

std::string healthProblem(const HealthReport& r) {
  if (r.process.empty()) return "process is empty";
  if (r.process.size() > kMaxProcessId)
    return "process is " + std::to_string(r.process.size()) + " bytes, longer than " + std::to_string(kMaxProcessId);
  if (hasControl(r.process)) return "process holds a control character";
  if (r.program.empty() || r.program.size() > kMaxProgram ||
      !std::all_of(r.program.begin(), r.program.end(), isProgramChar))
    return "program '" + shown(r.program, 48) + "' is not 1 to 64 of [A-Za-z0-9._-]";
  const std::string suffix = ":" + r.program;
  if (r.process.size() <= suffix.size() || r.process.compare(r.process.size() - suffix.size(), suffix.size(), suffix) != 0)
    return "process '" + shown(r.process, 48) + "' does not end with ':" + r.program + "'";
  if (r.host.size() > kMaxHost) return "host is " + std::to_string(r.host.size()) + " bytes, longer than 255";
  if (hasControl(r.host)) return "host holds a control character";
  if (r.state < 0 || r.state > 2) return "state " + std::to_string(r.state) + " is none of starting, running, stopping";
  if (r.stamp_ns < 0) return "stamp_ns is negative";
  if (auto p = numberProblem(r.uptime_s); !p.empty()) return "uptime_s " + p;
  if (auto p = numberProblem(r.period_s); !p.empty()) return "period_s " + p;
  if (r.period_s == 0.0 || r.period_s > kMaxPeriod) return "period_s is not in (0, 3600]";
  if (auto p = numberProblem(r.latency_p50_us); !p.empty()) return "latency_p50_us " + p;
  if (auto p = numberProblem(r.latency_p99_us); !p.empty()) return "latency_p99_us " + p;
  if (r.latency_p50_us > r.latency_p99_us) return "latency_p50_us is above latency_p99_us";
  return {};
}

const char* stateName(ProcessState state) {
  switch (state) {
    case ProcessState::Starting: return "starting";
    case ProcessState::Running: return "running";
    case ProcessState::Stopping: return "stopping";
    case ProcessState::Stopped: return "stopped";
    case ProcessState::Gone: return "gone";
  }
  return "gone";
}

HealthTable::HealthTable(std::size_t max_processes) : max_processes_(std::max<std::size_t>(1, max_processes)) {}

std::string HealthTable::refuseWith(std::string reason) {
  ++refused_;
  last_refusal_ = reason;
  return reason;
}

void HealthTable::refuse(std::uint64_t count, const std::string& reason) {
  if (count == 0) return;
  refused_ += count;
  last_refusal_ = reason;
}

bool HealthTable::isGone(const Entry& e, Clock::time_point now) const {
  if (e.unregistered || e.not_alive) return true;
  return std::chrono::duration<double>(now - e.received).count() > kMissedPeriods * e.last.period_s;
}

ProcessState HealthTable::stateOf(const Entry& e, Clock::time_point now) const {
  if (isGone(e, now)) return e.last.state == 2 ? ProcessState::Stopped : ProcessState::Gone;
  switch (e.last.state) {
    case 0: return ProcessState::Starting;
    case 1: return ProcessState::Running;
    default: return ProcessState::Stopping;
  }
}

std::string HealthTable::accept(const HealthReport& report, const std::string& writer, Clock::time_point now) {
  if (std::string problem = healthProblem(report); !problem.empty()) return refuseWith(problem);
  auto it = entries_.find(report.process);
  if (it == entries_.end()) {
    if (entries_.size() >= max_processes_) {
      // Make room from the rows that are gone, the longest gone first; never from live ones.
      auto oldest = entries_.end();
      for (auto e = entries_.begin(); e != entries_.end(); ++e)
        if (isGone(e->second, now) && (oldest == entries_.end() || e->second.received < oldest->second.received))
          oldest = e;
      if (oldest == entries_.end())
        return refuseWith("process '" + shown(report.process, 48) + "' is one more than the " +
                          std::to_string(max_processes_) + " live processes held (--max-processes)");
      entries_.erase(oldest);
    }
    it = entries_.emplace(report.process, Entry{}).first;
  } else if (it->second.writer == writer) {
    const Entry& e = it->second;
    if (report.frames < e.last.frames)
      return refuseWith("process '" + shown(report.process, 48) + "': frames went back from " +
                        std::to_string(e.last.frames) + " to " + std::to_string(report.frames));
  }
  Entry& e = it->second;
  if (e.writer == writer && report.stamp_ns > e.last.stamp_ns) {
    const double seconds = static_cast<double>(report.stamp_ns - e.last.stamp_ns) * 1e-9;
    e.frames_per_s = static_cast<double>(report.frames - e.last.frames) / seconds;
  } else if (e.writer != writer) {
    e.frames_per_s = 0.0;  // another writer (a restarted process reusing the id): start afresh
  }
  e.last = report;
  e.writer = writer;
  e.received = now;
  e.unregistered = false;
  e.not_alive = false;
  return {};
}

void HealthTable::writerGone(const std::string& writer, bool unregistered, Clock::time_point now) {
  for (auto& [id, e] : entries_)
    if (e.writer == writer) {
      if (unregistered) e.unregistered = true;
      else e.not_alive = true;
      e.gone_since = now;
    }
}

void HealthTable::writerAlive(const std::string& writer) {
  for (auto& [id, e] : entries_)
    if (e.writer == writer) e.not_alive = false;
}

std::vector<HealthRow> HealthTable::rows(Clock::time_point now) {
  std::vector<HealthRow> out;
  for (auto it = entries_.begin(); it != entries_.end();) {
    const Entry& e = it->second;
    if (isGone(e, now)) {
      // Gone since the flag came, or since the sample it missed was due.
      const Clock::time_point since =
          (e.unregistered || e.not_alive)
              ? e.gone_since
              : e.received + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(kMissedPeriods * e.last.period_s));
      if (std::chrono::duration<double>(now - since).count() > kForgetAfterSeconds) {
        it = entries_.erase(it);
        continue;
      }
    }
    HealthRow r;
    r.process = e.last.process;
    r.program = e.last.program;
    r.host = e.last.host;
    r.state = stateOf(e, now);
    r.age_s = std::max(0.0, std::chrono::duration<double>(now - e.received).count());
    r.uptime_s = e.last.uptime_s;
    r.frames = e.last.frames;
    r.frames_per_s = e.frames_per_s;
    r.dropped = e.last.dropped;
    r.lost = e.last.lost;
    r.invalid = e.last.invalid;
    r.latency_frames = e.last.latency_frames;
    r.latency_p50_us = e.last.latency_p50_us;
    r.latency_p99_us = e.last.latency_p99_us;
    out.push_back(std::move(r));
    ++it;
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const HealthRow& a, const HealthRow& b) { return a.program < b.program; });
  return out;
}

std::string formatTable(const std::vector<HealthRow>& rows, const HealthTable& table) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-13s %-40s %-8s %6s %10s %8s %8s %8s %8s %9s %9s\n", "PROGRAM", "PROCESS",
                "STATE", "AGE", "FRAMES", "FRAMES/S", "DROPPED", "LOST", "INVALID", "P50_US", "P99_US");
  out += line;
  for (const HealthRow& r : rows) {
    std::snprintf(line, sizeof(line), "%-13s %-40s %-8s %5.1fs %10llu %8.1f %8llu %8llu %8llu %9.1f %9.1f\n",
                  r.program.c_str(), shown(r.process, 40).c_str(), stateName(r.state), r.age_s,
                  static_cast<unsigned long long>(r.frames), r.frames_per_s, static_cast<unsigned long long>(r.dropped),
                  static_cast<unsigned long long>(r.lost), static_cast<unsigned long long>(r.invalid), r.latency_p50_us,
                  r.latency_p99_us);
    out += line;
  }
  if (rows.empty()) out += "(no process on cort/health yet)\n";
  if (table.refused() > 0)
    out += "refused " + std::to_string(table.refused()) + " cort/health sample(s); the last: " +
           shown(table.lastRefusal(), 200) + "\n";
  return out;
}

nlohmann::json toJson(const std::vector<HealthRow>& rows, const HealthTable& table) {
  nlohmann::json processes = nlohmann::json::array();
  for (const HealthRow& r : rows)
    processes.push_back({{"program", r.program},
                         {"process", r.process},
                         {"host", r.host},
                         {"state", stateName(r.state)},
                         {"age_s", r.age_s},
                         {"uptime_s", r.uptime_s},
                         {"frames", r.frames},
                         {"frames_per_s", r.frames_per_s},
                         {"dropped", r.dropped},
                         {"lost", r.lost},
                         {"invalid", r.invalid},
                         {"latency_frames", r.latency_frames},
                         {"latency_p50_us", r.latency_p50_us},
                         {"latency_p99_us", r.latency_p99_us}});
  return {{"processes", processes},
          {"refused", table.refused()},
          {"last_refusal", table.lastRefusal()},
          {"max_processes", table.maxProcesses()}};
}

}  // namespace cort::status
