#include "detection_publisher.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "cort.h"
#include "cort/io/formats.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort_qos.hpp"

namespace cort::cyclone_peer {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// At full speed, wait for acknowledgments every half history: a KEEP_LAST writer that runs a
// whole history (256 frames per stream) ahead of a reader would replace frames the reader has not
// got yet. cort-replay does the same.
constexpr std::uint64_t kAckEvery = kDetectionsDepth / 2;

// DetectionFrame.stamp_ns: the steady clock (CLOCK_MONOTONIC on Linux), as every CORT publisher.
std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// DetectionFrame.stream is a bounded string (idl/cort.idl: string<80>, a char array in C).
constexpr std::size_t kMaxStream = sizeof(cort_msg_DetectionFrame::stream) - 1;

DetectionPublisherOptions checked(DetectionPublisherOptions options) {
  if (options.stream.size() > kMaxStream)
    throw std::invalid_argument("--stream is " + std::to_string(options.stream.size()) +
                                " bytes, longer than DetectionFrame.stream's bound of " + std::to_string(kMaxStream));
  return options;
}

}  // namespace

DetectionPublisher::DetectionPublisher(DetectionPublisherOptions options)
    : options_(checked(std::move(options))),
      sequence_(io::readKittiDetections(options_.input, ClassNames(options_.classes))),
      participant_(dds_create_participant(static_cast<dds_domainid_t>(options_.domain), nullptr, nullptr),
                   "cannot join DDS domain " + std::to_string(options_.domain)),
      topic_(dds_create_topic(participant_.handle(), &cort_msg_DetectionFrame_desc, "cort/detections", nullptr,
                              nullptr),
             "cannot create topic cort/detections"),
      writer_(dds_create_writer(participant_.handle(), topic_.handle(), detectionsWriterQos().get(), nullptr),
              "cannot create a cort/detections writer") {
  for (std::string& name : options_.classes) class_names_.push_back(name.data());
}

bool DetectionPublisher::waitForSubscribers() {
  const auto deadline = Clock::now() + std::chrono::duration<double>(options_.wait_timeout_s);
  while (!stop_) {
    dds_publication_matched_status_t matched{};
    check(dds_get_publication_matched_status(writer_.handle(), &matched), "reading the cort/detections match status");
    if (static_cast<int>(matched.current_count) >= options_.wait_subscribers) {
      std::cerr << "cort-cyclone-peer: " << matched.current_count << " cort/detections reader(s) matched" << std::endl;
      return true;
    }
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

bool DetectionPublisher::waitForAcknowledgments() {
  while (!stop_) {
    const dds_return_t r = dds_wait_for_acks(writer_.handle(), DDS_MSECS(100));
    if (r == DDS_RETCODE_OK) return true;
    if (r != DDS_RETCODE_TIMEOUT) check(r, "waiting for cort/detections acknowledgments");
  }
  return false;
}

void DetectionPublisher::publish(const Frame& frame) {
  std::vector<cort_msg_Detection> detections(frame.detections.size());
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = frame.detections[i];
    detections[i].class_id = d.class_id;
    detections[i].score = d.score;
    detections[i].box = {d.box.x1, d.box.y1, d.box.x2, d.box.y2};
  }
  // The message borrows its strings and sequences (_release false): dds_write serializes them
  // before it returns.
  cort_msg_DetectionFrame message{};
  options_.stream.copy(message.stream, kMaxStream);  // fits (checked): the array's NUL stays
  message.frame = frame.number;
  message.stamp_ns = nowNs();
  message.frame_rate = 0.0f;  // stamp_ns is the publication time, not a camera's: no rate to derive gaps from
  message.width = 0;          // unknown
  message.height = 0;
  message.class_names = {static_cast<std::uint32_t>(class_names_.size()), static_cast<std::uint32_t>(class_names_.size()),
                         class_names_.data(), false};
  message.end_of_stream = false;
  message.detections = {static_cast<std::uint32_t>(detections.size()), static_cast<std::uint32_t>(detections.size()),
                        detections.data(), false};
  check(dds_write(writer_.handle(), &message),
        "cort/detections stream " + options_.stream + " frame " + std::to_string(frame.number) + ": write failed");
}

void DetectionPublisher::run() {
  if (options_.wait_subscribers > 0) {
    summary_.subscribers_matched = waitForSubscribers();
    if (!summary_.subscribers_matched && !stop_)
      std::cerr << "cort-cyclone-peer: warning: fewer than " << options_.wait_subscribers
                << " cort/detections subscriber(s) after " << options_.wait_timeout_s << " s; publishing anyway\n";
  }
  const bool max_speed = options_.rate_hz <= 0.0;
  const auto period = max_speed ? Clock::duration::zero()
                                : std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.rate_hz));
  auto next = Clock::now();
  for (const Frame& frame : sequence_.frames) {
    if (stop_) return;
    if (!max_speed) {
      while (Clock::now() < next && !stop_) std::this_thread::sleep_for(std::min<Clock::duration>(next - Clock::now(), 100ms));
      next += period;
    } else if (summary_.frames > 0 && summary_.frames % kAckEvery == 0 && !waitForAcknowledgments()) {
      return;
    }
    publish(frame);
    ++summary_.frames;
    summary_.detections += frame.detections.size();
  }
  summary_.complete = waitForAcknowledgments();
}

}  // namespace cort::cyclone_peer
