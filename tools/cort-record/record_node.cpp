#include "record_node.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"

namespace fs = std::filesystem;

namespace cort::tools {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::string& createdFolder(const std::string& folder) {
  fs::create_directories(folder);
  return folder;
}

}  // namespace

RecordNode::RecordNode(RecordNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log ? *options_.log : std::cerr),
      writer_(createdFolder(options_.output), options_.format, options_.classes, options_.output_params),
      participant_("cort-record", options_.domain) {
  // A deep queue: the listener never blocks, and a recorder must not drop what DDS delivered.
  reader_ = std::make_unique<TracksReader>(participant_, dds::topic::kTracks, dds::tracksQos(), 1u << 16);
  if (options_.busy_poll) reader_->setWaitMode(dds::WaitMode::Spin);
  summary_.domain = participant_.domainId();
}

RecordNode::~RecordNode() = default;

bool RecordNode::finished() const {
  return stop_ || dds::shutdownRequested() || (options_.count > 0 && summary_.messages >= options_.count) ||
         (options_.expect_frames > 0 && summary_.frames >= options_.expect_frames);
}

void RecordNode::run() {
  if (options_.progress)
    log_ << "cort-record: domain " << summary_.domain << ", recording cort/tracks to " << options_.output << "/\n";
  auto last = Clock::now();
  while (!finished()) {
    auto message = reader_->take(100ms);
    const auto now = Clock::now();
    if (!message) {
      if (options_.idle_timeout_s > 0 && summary_.messages > 0 &&
          std::chrono::duration<double>(now - last).count() >= options_.idle_timeout_s)
        break;
      continue;
    }
    last = now;
    onMessage(*message, now);
  }
  finish();
}

void RecordNode::onMessage(const msg::TrackFrame& message, Clock::time_point now) {
  if (summary_.messages++ == 0) first_arrival_ = now;
  last_arrival_ = now;
  if (options_.latency) {
    const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
    latencies_.add(static_cast<double>(now_ns - message.stamp_ns()) / 1000.0);
  }
  if (options_.echo) {
    std::printf("%s %lld %zu %.1f\n", message.stream().c_str(), static_cast<long long>(message.frame()),
                message.tracks().size(), static_cast<double>(message.timings().total_us()));
    std::fflush(stdout);
  }
  FrameResult result;
  try {
    result = dds::toFrameResult(message);
    writer_.check(result.tracks);
  } catch (const std::exception& e) {
    ++summary_.invalid;
    log_ << "cort-record: warning: skipping message (" << message.stream() << "): " << e.what() << "\n";
    return;
  }
  StreamOrder& s = streams_[message.stream()];
  if (s.file == nullptr) s.file = &writer_.file(message.stream());
  const std::int64_t frame = message.frame();
  if ((s.started && frame < s.next) || s.held.count(frame)) {
    ++summary_.repeated;
    log_ << "cort-record: warning: " << message.stream() << " frame " << frame << " repeated, ignored\n";
    return;
  }
  ++summary_.frames;
  if (!s.started || frame == s.next) {
    s.started = true;
    write(s, frame, result.tracks);
  } else {
    s.held.emplace(frame, std::move(result.tracks));
  }
  drain(s, false);
}

// Frames are written, and their tracks counted, in frame order: a track's Deleted report then
// always follows its last reported frame, which keeps the id count bounded.
void RecordNode::write(StreamOrder& s, std::int64_t frame, const std::vector<TrackReport>& tracks) {
  s.file->writeFrame(frame, tracks);
  s.next = frame + 1;
}

void RecordNode::drain(StreamOrder& s, bool all) {
  while (!s.held.empty() && (all || s.held.begin()->first == s.next || s.held.size() > kMaxHeld)) {
    write(s, s.held.begin()->first, s.held.begin()->second);
    s.held.erase(s.held.begin());
  }
}

void RecordNode::finish() {
  for (auto& [name, s] : streams_) drain(s, true);
  writer_.close();
  for (const auto& [name, f] : writer_.files()) {
    summary_.streams.push_back({name, f.frames(), f.rows(), f.tracks(), f.path()});
    summary_.tracks += f.tracks();
  }
  // Arrival rate from the first to the last message: the throughput the pipeline sustained.
  summary_.arrival_span_s = std::chrono::duration<double>(last_arrival_ - first_arrival_).count();
  summary_.arrival_fps = summary_.messages > 1 && summary_.arrival_span_s > 0
                             ? static_cast<double>(summary_.messages - 1) / summary_.arrival_span_s
                             : 0.0;
  summary_.dropped = reader_->dropped();
  summary_.lost = reader_->lost();
  summary_.latency_measured = options_.latency;
  summary_.latency_p50_us = latencies_.percentile(50);
  summary_.latency_p99_us = latencies_.percentile(99);
  summary_.latency_max_us = latencies_.max();
  summary_.latency_mean_us = latencies_.mean();
  summary_.latency_count = latencies_.count();
  if (summary_.dropped > 0) log_ << "cort-record: warning: " << summary_.dropped << " messages dropped\n";
  if (summary_.lost > 0)
    log_ << "cort-record: warning: " << summary_.lost
         << " messages lost before they reached the recorder (it fell a whole history behind the tracker;"
            " run cort-tracker --lossless to make the tracker wait)\n";
}

nlohmann::json toJson(const RecordSummary& summary) {
  nlohmann::json j{{"domain", summary.domain},
                   {"messages", summary.messages},
                   {"frames", summary.frames},
                   {"invalid", summary.invalid},
                   {"repeated", summary.repeated},
                   {"tracks", summary.tracks},
                   {"stream_count", summary.streams.size()},
                   {"streams", nlohmann::json::object()},
                   {"arrival_span_s", summary.arrival_span_s},
                   {"arrival_fps", summary.arrival_fps},
                   {"dropped", summary.dropped},
                   {"lost", summary.lost}};
  for (const auto& s : summary.streams)
    j["streams"][s.stream] = {{"frames", s.frames}, {"rows", s.rows}, {"tracks", s.tracks}, {"output", s.output}};
  if (summary.latency_measured)
    j["latency_us"] = {{"p50", summary.latency_p50_us}, {"p99", summary.latency_p99_us},
                       {"max", summary.latency_max_us}, {"mean", summary.latency_mean_us},
                       {"count", summary.latency_count}};
  return j;
}

}  // namespace cort::tools
