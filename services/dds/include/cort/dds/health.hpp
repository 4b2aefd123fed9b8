#pragma once
// HealthPublisher: one process's samples on cort/health (idl/cort.idl Health; QoS in qos.hpp
// healthQos; docs/dds-interface.md), written once for every CORT process.
//
// It has no thread of its own. The process's own loop feeds it (addLatency per frame) and calls
// poll() each time round with a function that reads its counters, so the figures are read on the
// thread that writes them: no lock, no race, and a loop that hangs stops publishing, which is
// what a reader should see (cort-status shows such a process as gone after a few periods).
// Calls are never concurrent: they come from the loop's thread (construction and destruction
// may come from the thread that starts and joins it).
//
// Lifecycle: the constructor publishes HEALTH_STARTING (a reader that already listens sees the
// process at once), poll() publishes HEALTH_RUNNING once a period has passed since the last
// sample, and stop() (or the destructor) publishes HEALTH_STOPPING with the final figures,
// unregisters the instance and waits, bounded, for the readers to acknowledge both. A process
// that dies loses liveliness instead (kHealthLeaseSeconds).
//
// Memory is fixed: one histogram of the period's per-frame times (app::LatencyHistogram, 15 KB),
// cleared at each sample. A period of 0 (--health-period 0) turns it off: no writer is created
// and every call does nothing.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "cort/app/latency_histogram.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"

namespace cort::dds {

// What a process counts since it started (docs/operating.md, "Reading health", says what each
// program counts).
struct HealthFigures {
  std::uint64_t frames = 0;   // frames handled
  std::uint64_t dropped = 0;  // input let go because the process fell behind
  std::uint64_t lost = 0;     // input DDS reported lost before it arrived
  std::uint64_t invalid = 0;  // input refused
};

// The longest program name a Health sample may carry (cort-status refuses longer ones).
inline constexpr std::size_t kMaxProgramName = 64;

class HealthPublisher {
 public:
  using Clock = std::chrono::steady_clock;

  // `program`: the binary's name ("cort-tracker"); the process id is "<host>:<pid>:<program>".
  // `period_s` <= 0: off. Throws std::invalid_argument for a program name that is not
  // [A-Za-z0-9._-]{1,64} or a process id longer than its key's bound, std::runtime_error when
  // the writer cannot be created.
  HealthPublisher(Participant& participant, const std::string& program, double period_s);
  ~HealthPublisher();
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;

  // One frame's own time (microseconds), for the period's percentiles.
  void addLatency(double us) {
    if (writer_) latency_.add(us);
  }
  // Publishes `state` (HEALTH_RUNNING, or HEALTH_STARTING from a start-up wait) with figures()
  // when a period has passed since the last sample. figures() is called only then.
  template <class Figures>
  void poll(Figures&& figures, msg::HealthState state = msg::HEALTH_RUNNING) {
    if (!writer_) return;
    const Clock::time_point now = Clock::now();
    if (now < next_) return;
    publish(state, figures(), now);
  }
  // Publishes HEALTH_STOPPING with the final figures and unregisters (once; later calls and the
  // destructor do nothing). Waits at most `ack_timeout` for the readers' acknowledgments.
  void stop(const HealthFigures& figures, std::chrono::milliseconds ack_timeout = std::chrono::milliseconds(1000));

  // Samples it could not write (Fast DDS refused them).
  std::uint64_t publishFailures() const { return publish_failures_; }

 private:
  using HealthWriter = Writer<msg::Health, msg::HealthPubSubType>;
  void publish(msg::HealthState state, const HealthFigures& figures, Clock::time_point now);

  std::string process_;
  std::chrono::nanoseconds period_{0};
  Clock::time_point started_;
  Clock::time_point next_;
  std::unique_ptr<HealthWriter> writer_;
  msg::Health sample_;
  app::LatencyHistogram latency_;
  HealthFigures last_;
  std::uint64_t publish_failures_ = 0;
};

}  // namespace cort::dds
