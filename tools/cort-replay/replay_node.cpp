#include "replay_node.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cort/app/progress_bar.hpp"
#include "cort/app/run_main.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stamp.hpp"
#include "cort/io/formats.hpp"

namespace cort::tools {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Checked before any DDS entity exists.
ReplayNodeOptions checked(ReplayNodeOptions options) {
  if (!options.stream.empty() && options.sequences.size() != 1)
    throw app::UsageError("--stream needs a single sequence (input has " + std::to_string(options.sequences.size()) +
                          ")");
  // Stream names are bounded keys (message_keys.hpp): a longer one would be truncated, and two
  // sequences could become one stream.
  if (!options.stream.empty()) {
    if (const std::string problem = dds::streamNameProblem(options.stream); !problem.empty())
      throw app::UsageError("--stream '" + dds::printable(options.stream) + "' " + problem);
  } else {
    for (const app::SequenceInput& input : options.sequences)
      dds::checkStreamName(input.name, "sequence name (the stream name; rename it with --stream)");
  }
  return options;
}

// "10 Hz", "2.5 Hz", "1e+06 Hz": the pace as given, with no integer conversion to overflow.
std::string hzText(double hz) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g Hz", hz);
  return text;
}

}  // namespace

ReplayNode::ReplayNode(ReplayNodeOptions options)
    : options_(checked(std::move(options))),
      log_(options_.log ? *options_.log : std::cerr),
      participant_("cort-replay", options_.domain, options_.security) {
  const auto streams = static_cast<std::int32_t>(options_.max_streams);
  detections_ = std::make_unique<DetectionsWriter>(participant_, dds::topic::kDetections,
                                                   dds::detectionsQos(options_.reliability).withMaxStreams(streams));
  if (options_.embeddings)
    embeddings_ = std::make_unique<EmbeddingsWriter>(participant_, dds::topic::kEmbeddings,
                                                     dds::embeddingsQos(options_.reliability).withMaxStreams(streams));
  summary_.domain = participant_.domainId();
  health_ = std::make_unique<dds::HealthPublisher>(participant_, "cort-replay", options_.health_period_s);
}

ReplayNode::~ReplayNode() = default;

void ReplayNode::pollHealth(msg::HealthState state) {
  health_->poll([this] { return dds::HealthFigures{published_, 0, 0, 0}; }, state);
}

bool ReplayNode::stopping() const { return stop_ || dds::shutdownRequested(); }

// Waits in short slices so that stop() and Ctrl-C stay responsive.
template <class W>
bool ReplayNode::waitForReaders(W& writer) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(options_.wait_timeout_s);
  while (!stopping()) {
    if (writer.waitForReaders(options_.wait_subscribers, 50ms)) return true;
    pollHealth(msg::HEALTH_STARTING);
    if (Clock::now() >= deadline) return false;
  }
  return false;
}

bool ReplayNode::waitForAcknowledgments() {
  while (!stopping()) {
    const bool done = detections_->waitForAcknowledgments(100ms) && (!embeddings_ || embeddings_->waitForAcknowledgments(100ms));
    if (done) return true;
    pollHealth();
  }
  return false;
}

void ReplayNode::run() {
  if (options_.wait_subscribers > 0) {
    if (options_.progress)
      log_ << "cort-replay: domain " << summary_.domain
           << (participant_.securityProfile().empty() ? "" : " (secured: " + participant_.securityProfile() + ")") << ", waiting for " << options_.wait_subscribers
           << " subscriber(s)\n";
    bool ok = waitForReaders(*detections_);
    if (ok && embeddings_) ok = waitForReaders(*embeddings_);
    summary_.subscribers_matched = ok;
    if (!stopping() && !ok)
      log_ << "cort-replay: warning: fewer than " << options_.wait_subscribers << " subscriber(s) after "
           << options_.wait_timeout_s << " s; publishing anyway\n";
  }
  const auto start = Clock::now();
  app::ProgressBar bar(options_.sequences.size() * 1000, options_.progress);
  for (std::size_t s = 0; s < options_.sequences.size() && !stopping(); ++s) publish(options_.sequences[s], s, bar);
  bar.clear();
  const bool reliable = options_.reliability == dds::Reliability::Reliable;
  const bool acknowledged = !reliable || waitForAcknowledgments();
  summary_.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary_.frames_per_second = summary_.seconds > 0 ? static_cast<double>(summary_.frames) / summary_.seconds : 0.0;
  summary_.interrupted = stopping() || !acknowledged;
  health_->stop(dds::HealthFigures{published_, 0, 0, 0});
}

void ReplayNode::publish(const app::SequenceInput& input, std::size_t index, app::ProgressBar& bar) {
  // Checked whole first (a bad file publishes nothing), then read frame by frame while publishing.
  app::SequenceStream seq(input, options_.classes);
  if (!seq.streamed() && input.format != app::InputFormat::PointRcnn && options_.progress)
    log_ << "cort-replay: " << input.name << ": rows not sorted by frame: read whole, not streamed\n";
  const std::string stream = options_.stream.empty() ? input.name : options_.stream;
  double recorded_rate = 10.0;
  dds::StreamInfo info{stream, 0, 1242, 375};
  if (!input.seqinfo.empty()) {
    const io::SeqInfo si = io::readSeqInfo(input.seqinfo);
    if (si.frame_rate > 0) recorded_rate = si.frame_rate;
    if (si.width > 0 && si.height > 0) {
      info.width = static_cast<std::uint32_t>(si.width);
      info.height = static_cast<std::uint32_t>(si.height);
    }
  }
  if (options_.image_size) std::tie(info.width, info.height) = *options_.image_size;
  const double hz = (options_.rate > 0 ? options_.rate : recorded_rate) * options_.speed;
  // A seqinfo frameRate is any positive number: a pace slower than a frame per 10^6 s would
  // overflow the period (and is no replay).
  if (!options_.max_speed && !(hz >= 1e-6 && hz <= 1e12))
    throw std::invalid_argument(stream + ": a pace of " + std::to_string(hz) +
                                " frames per second (rate x --speed) is outside [1e-6, 1e12]");
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
  // RELIABLE KEEP_LAST replaces unacknowledged samples once the history (kDetectionsDepth per
  // stream) is full, so at full speed wait for acknowledgments every half history.
  const bool reliable = options_.reliability == dds::Reliability::Reliable;
  constexpr std::size_t kAckEvery = dds::kDetectionsDepth / 2;

  ReplayStreamSummary s{stream, 0, 0, 0.0, options_.max_speed ? 0.0 : hz};
  const auto seq_start = Clock::now();
  auto next = seq_start;
  while (!stopping()) {
    const Frame* read = seq.next();
    if (read == nullptr) break;
    const Frame& frame = *read;
    if (!options_.max_speed) {
      while (Clock::now() < next && !stopping()) {
        std::this_thread::sleep_for(std::min<Clock::duration>(next - Clock::now(), 100ms));
        pollHealth();
      }
      next += period;
    } else if (reliable && s.frames > 0 && s.frames % kAckEvery == 0) {
      if (!waitForAcknowledgments()) break;
    }
    const auto frame_started = Clock::now();
    // stamp_ns is the publication time, for end-to-end latency, not the capture time, so
    // frame_rate stays 0 (toDetectionsMessage): the tracker then counts the frames in between by
    // their numbers, as cort-track does, and not by these stamps (which follow the pace, and
    // bunch up at --max-speed).
    info.stamp_ns = dds::stampNs();
    // Embeddings first: the tracker joins them to the detections of the same frame.
    if (embeddings_) {
      const msg::EmbeddingFrame embeddings = dds::toEmbeddingsMessage(frame, stream, "recorded");
      if (!embeddings_->write(embeddings))
        throw std::runtime_error(embeddings_->describeFailure(embeddings, stream) + ", frame " +
                                 std::to_string(frame.number) + " not published");
    }
    msg::DetectionFrame detections = dds::toDetectionsMessage(frame, info);
    // The table the class ids index: the tracker refuses frames whose table is not its own. Lent
    // to each frame and taken back, not copied per frame.
    detections.class_names(std::move(class_names_));
    const bool written = detections_->write(detections);
    class_names_ = std::move(detections.class_names());
    if (!written)
      throw std::runtime_error(detections_->describeFailure(detections, stream) + ", frame " +
                               std::to_string(frame.number) + " not published");
    ++s.frames;
    ++published_;
    health_->addLatency(std::chrono::duration<double, std::micro>(Clock::now() - frame_started).count());
    pollHealth();
    s.detections += frame.detections.size();
    if ((s.frames & 63) == 0) bar.update(index * 1000 + s.frames * 1000 / seq.frameCount(), stream);
  }
  if (!stopping() && seq.frameCount() > 0) endStream(stream, seq.lastFrame());
  s.seconds = std::chrono::duration<double>(Clock::now() - seq_start).count();
  summary_.frames += s.frames;
  summary_.detections += s.detections;
  if (options_.progress) {
    bar.clear();
    log_ << "cort-replay: " << stream << ": " << s.frames << " frames, " << s.detections << " detections in "
         << s.seconds << " s ("
         << (options_.max_speed ? std::string("max speed") : hzText(hz)) << ")\n";
  }
  summary_.streams.push_back(std::move(s));
}

void ReplayNode::endStream(const std::string& stream, std::int64_t last_frame) {
  // Wait until the sequence's frames and embeddings are acknowledged: the tracker then holds its
  // last frame's embeddings before it sees the end and tracks the frames still waiting.
  if (options_.reliability == dds::Reliability::Reliable && !waitForAcknowledgments()) return;
  msg::DetectionFrame end;
  end.stream(stream);
  end.frame(last_frame);
  end.stamp_ns(dds::stampNs());
  end.end_of_stream(true);
  if (!detections_->write(end))
    throw std::runtime_error(detections_->describeFailure(end, stream) + ", its end_of_stream not published");
  // The stream is over: free its instance on both topics (a writer holds a bounded number), which
  // happens once everything is acknowledged (dds::Writer): at once after this wait.
  if (options_.reliability == dds::Reliability::Reliable) (void)waitForAcknowledgments();
  detections_->unregisterWhenAcknowledged(end);
  if (embeddings_) {
    msg::EmbeddingFrame key;
    key.stream(stream);
    embeddings_->unregisterWhenAcknowledged(key);
  }
  // The writers forget an instance once its unregistration is acknowledged (Fast DDS 2.9.1
  // DataWriterImpl::onWriterChangeReceivedByAll): then the next sequence has the room, even with
  // --max-streams 1.
  if (options_.reliability == dds::Reliability::Reliable) (void)waitForAcknowledgments();
  ++summary_.ends;
}

nlohmann::json toJson(const ReplaySummary& summary) {
  nlohmann::json j{{"domain", summary.domain},
                   {"frames", summary.frames},
                   {"detections", summary.detections},
                   {"seconds", summary.seconds},
                   {"frames_per_second", summary.frames_per_second},
                   {"ends", summary.ends},
                   {"subscribers_matched", summary.subscribers_matched},
                   {"interrupted", summary.interrupted},
                   {"streams", nlohmann::json::array()}};
  for (const auto& s : summary.streams)
    j["streams"].push_back({{"stream", s.stream}, {"frames", s.frames}, {"detections", s.detections},
                            {"seconds", s.seconds}, {"rate_hz", s.rate_hz}});
  return j;
}

}  // namespace cort::tools
