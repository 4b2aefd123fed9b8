#include "ping_hop.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "ping_image.hpp"
#include "ping_shared_image.hpp"
#include "ping_stamps.hpp"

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
[[noreturn]] void subscriberProcess(const PingHopOptions& options, const PingStamps* stamps, Pipe& ready, Pipe& result) {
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
    o.warmup = options.publisher.warmup;
    o.payload = options.publisher.payload;
    o.image = options.publisher.image;
    o.stamps = stamps;
    const auto serve = [&](auto& subscriber) {
      const char ok = 1;
      if (::write(ready.fd[1], &ok, 1) != 1) throw std::runtime_error("cannot tell the publisher it is ready");
      ready.closeWrite();
      subscriber.run();
      const PingReceived& r = subscriber.summary();
      if (::write(result.fd[1], &r, sizeof r) != static_cast<ssize_t>(sizeof r)) code = 1;
    };
    if (o.payload == PingPayload::Image) {
      ImagePingSubscriber subscriber(o);
      serve(subscriber);
    } else if (o.payload == PingPayload::SharedImage) {
      SharedImagePingSubscriber subscriber(o);
      serve(subscriber);
    } else {
      PingSubscriber subscriber(o);
      serve(subscriber);
    }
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
  const PingPublisherOptions& pub = summary_.options.publisher;
  // Made before the fork: the same memory in both processes.
  std::unique_ptr<PingStamps> stamps;
  if (pub.payload == PingPayload::Image) stamps = std::make_unique<PingStamps>(pub.warmup + pub.count);
  Pipe ready, result;
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (child == 0) subscriberProcess(summary_.options, stamps.get(), ready, result);
  ready.closeWrite();
  result.closeWrite();

  std::string error;
  bool got = false;
  // The publisher outlives the subscriber's run: it is destroyed only once the subscriber has
  // reported. A data-sharing reader reads the writer's sample pool, and Fast DDS 2.9.1 unmaps
  // that pool when the writer goes away, even with samples of it not yet taken: taking one then
  // read unmapped memory (SIGSEGV in the subscriber, 3 of about 70 shared-on runs before this).
  const auto awaitSubscriber = [&] {
    got = ::read(result.fd[0], &summary_.received, sizeof summary_.received) ==
          static_cast<ssize_t>(sizeof summary_.received);
  };
  const auto publish = [&](auto& publisher) {
    publisher.run();
    summary_.sent = publisher.summary();
    awaitSubscriber();
  };
  try {
    char byte = 0;
    if (::read(ready.fd[0], &byte, 1) != 1) throw std::runtime_error("the subscriber process failed to start");
    if (pub.payload == PingPayload::Image) {
      ImagePingPublisher publisher(pub, *stamps);
      publish(publisher);
    } else if (pub.payload == PingPayload::SharedImage) {
      SharedImagePingPublisher publisher(pub);
      publish(publisher);
    } else {
      PingPublisher publisher(pub);
      publish(publisher);
    }
  } catch (const std::exception& e) {
    error = e.what();
    ::kill(child, SIGTERM);
    awaitSubscriber();
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!error.empty()) throw std::runtime_error(error);
  if (WIFSIGNALED(status))
    throw std::runtime_error("the subscriber process was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
                             strsignal(WTERMSIG(status)) + ")");
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("the subscriber process failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
}

namespace {

nlohmann::json toJson(const PingTimes& t) {
  return {{"p50", t.p50_us}, {"p99", t.p99_us}, {"max", t.max_us}, {"mean", t.mean_us}};
}

const char* payloadName(PingPayload payload) {
  switch (payload) {
    case PingPayload::Image: return "image";
    case PingPayload::SharedImage: return "shared-image";
    case PingPayload::Detections: break;
  }
  return "detections";
}

}  // namespace

nlohmann::json toJson(const PingHopSummary& s) {
  const PingReceived& r = s.received;
  nlohmann::json out = {{"sent", s.sent.sent},
          {"count", s.options.publisher.count},
          {"warmup", s.options.publisher.warmup},
          {"received", r.received},
          {"lost", s.options.publisher.count - std::min(r.received, s.options.publisher.count)},
          {"rate_hz", s.options.publisher.rate_hz},
          {"detections", s.options.publisher.detections},
          {"reliability", s.options.publisher.reliability == dds::Reliability::Reliable ? "reliable" : "best-effort"},
          {"busy_poll", s.options.subscriber_wait == dds::WaitMode::Spin},
          {"latency_us", {{"p50", r.p50_us}, {"p99", r.p99_us}, {"max", r.max_us}, {"mean", r.mean_us}}},
          {"arrival_fps", r.arrival_fps},
          {"send_s", s.sent.send_s},
          {"payload", payloadName(s.options.publisher.payload)}};
  if (s.options.publisher.payload != PingPayload::Detections) {
    const PingImageOptions& image = s.options.publisher.image;
    const bool shared = s.options.publisher.payload == PingPayload::SharedImage;
    out["image"] = {{"width", image.width},
                    {"height", image.height},
                    {"encoding", image.encoding == vision::ImageEncoding::Jpeg && !shared ? "jpeg" : "bgr8"},
                    {"jpeg_quality", image.jpeg_quality},
                    {"data_sharing", shared && image.data_sharing},
                    {"bytes_mean", s.sent.bytes_mean},
                    {"bad_images", r.bad_images}};
    out["prepare_us"] = toJson(s.sent.prepare);
    out["consume_us"] = toJson(r.consume);
  } else {
    out["dds_hop_us"] = toJson(r.dds_hop);
    out["handoff_us"] = toJson(r.handoff);
  }
  return out;
}

}  // namespace cort::tools
