#include "ping_hop.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace cort::tools {

namespace {

// A pipe whose ends close with it.
struct Pipe {
  int fd[2] = {-1, -1};
  Pipe() {
    if (::pipe(fd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  ~Pipe() {
    closeRead();
    closeWrite();
  }
  void closeRead() { close(0); }
  void closeWrite() { close(1); }
  void close(int i) {
    if (fd[i] >= 0) ::close(fd[i]);
    fd[i] = -1;
  }
};

// The subscriber process: never returns.
[[noreturn]] void subscriberProcess(const PingHopOptions& options, Pipe& ready, Pipe& result) {
  ready.closeRead();
  result.closeRead();
  int code = 0;
  try {
    PingSubscriberOptions o;
    o.domain = options.publisher.domain;
    o.security = options.publisher.security;
    o.reliability = options.publisher.reliability;
    o.wait_mode = options.subscriber_wait;
    o.count = options.publisher.count;
    PingSubscriber subscriber(o);
    const char ok = 1;
    if (::write(ready.fd[1], &ok, 1) != 1) throw std::runtime_error("cannot tell the publisher it is ready");
    ready.closeWrite();
    subscriber.run();
    const PingReceived& r = subscriber.summary();
    if (::write(result.fd[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) code = 1;
  } catch (const std::exception& e) {
    std::cerr << "cort-ping (subscriber): error: " << e.what() << "\n";
    code = 1;
  }
  result.closeWrite();
  std::_Exit(code);  // skip the parent's static destructors (none are DDS's in this process)
}

}  // namespace

PingHop::PingHop(PingHopOptions options) { summary_.options = options; }

void PingHop::run() {
  Pipe ready, result;
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (child == 0) subscriberProcess(summary_.options, ready, result);
  ready.closeWrite();
  result.closeWrite();

  std::string error;
  try {
    char byte = 0;
    if (::read(ready.fd[0], &byte, 1) != 1) throw std::runtime_error("the subscriber process failed to start");
    PingPublisher publisher(summary_.options.publisher);
    publisher.run();
    summary_.sent = publisher.summary();
  } catch (const std::exception& e) {
    error = e.what();
    ::kill(child, SIGTERM);
  }
  const bool got = ::read(result.fd[0], &summary_.received, sizeof summary_.received) ==
                   static_cast<ssize_t>(sizeof summary_.received);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!error.empty()) throw std::runtime_error(error);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("the subscriber process failed");
}

nlohmann::json toJson(const PingHopSummary& s) {
  const PingReceived& r = s.received;
  return {{"sent", s.sent.sent},
          {"count", s.options.publisher.count},
          {"received", r.received},
          {"lost", s.options.publisher.count - std::min(r.received, s.options.publisher.count)},
          {"rate_hz", s.options.publisher.rate_hz},
          {"detections", s.options.publisher.detections},
          {"reliability", s.options.publisher.reliability == dds::Reliability::Reliable ? "reliable" : "best-effort"},
          {"busy_poll", s.options.subscriber_wait == dds::WaitMode::Spin},
          {"latency_us", {{"p50", r.p50_us}, {"p99", r.p99_us}, {"max", r.max_us}, {"mean", r.mean_us}}},
          {"arrival_fps", r.arrival_fps},
          {"send_s", s.sent.send_s}};
}

}  // namespace cort::tools
