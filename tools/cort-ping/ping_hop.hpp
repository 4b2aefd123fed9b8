#pragma once
// PingHop: one bare DDS hop between two processes. run() forks the subscriber process
// (PingSubscriber, or the image ones) before any DDS entity exists (Fast DDS threads do not
// survive a fork), waits until its reader exists, runs the publisher (PingPublisher, or the image
// ones) here, and collects the subscriber's figures through a pipe before the publisher goes.

#include <nlohmann/json_fwd.hpp>

#include "ping_publisher.hpp"
#include "ping_subscriber.hpp"

namespace cort::tools {

struct PingHopOptions {
  PingPublisherOptions publisher;
  dds::WaitMode subscriber_wait = dds::WaitMode::Block;
};

struct PingHopSummary {
  PingHopOptions options;
  PingSent sent;
  PingReceived received;
  bool complete() const { return received.received == options.publisher.count; }
};

class PingHop {
 public:
  explicit PingHop(PingHopOptions options);
  // Throws std::runtime_error when a process cannot be started, the publisher fails (the
  // subscriber is stopped first) or the subscriber reports nothing.
  void run();
  const PingHopSummary& summary() const { return summary_; }

 private:
  PingHopSummary summary_;
};

nlohmann::json toJson(const PingHopSummary& summary);

}  // namespace cort::tools
