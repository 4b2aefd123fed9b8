#include "record_node.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stamp.hpp"

namespace fs = std::filesystem;

namespace cort::tools {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const std::string& createdFolder(const std::string& folder) {
  fs::create_directories(folder);
  return folder;
}

// The `index`-th file (0-based) of `stream`: OUT/S.txt, then OUT/S+2.txt, OUT/S+3.txt...
// resultFileName turns every '+' of a stream name into '_', so "S+2.txt" is no stream's first
// file.
fs::path runFile(const std::string& folder, const std::string& stream, std::uint32_t index) {
  std::string name = app::resultFileName(stream);
  if (index > 0) name.insert(name.size() - 4, "+" + std::to_string(index + 1));  // before ".txt"
  return fs::path(folder) / name;
}

}  // namespace

const char* toString(FileEnd end) {
  switch (end) {
    case FileEnd::EndOfStream: return "end_of_stream";
    case FileEnd::Restart: return "restart";
    case FileEnd::Exit: return "exit";
  }
  return "exit";
}

RecordNode::RecordNode(RecordNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log ? *options_.log : std::cerr),
      // No class table nor output policy of its own: each frame's come from its tracker.
      writer_(createdFolder(options_.output), options_.format, ClassNames(), OutputParams()),
      participant_("cort-record", options_.domain, options_.security) {
  // The configurations first: TRANSIENT_LOCAL brings those of trackers already running.
  configs_ = std::make_unique<ConfigReader>(participant_, dds::topic::kTrackerConfig, dds::trackerConfigQos(), 64);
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
    log_ << "cort-record: domain " << summary_.domain
         << (participant_.securityProfile().empty() ? "" : " (secured: " + participant_.securityProfile() + ")") << ", recording cort/tracks to " << options_.output << "/\n";
  while (!finished()) {
    takeConfigurations();
    auto message = reader_->take(100ms);
    const auto now = Clock::now();
    if (!message) {
      if (options_.idle_timeout_s > 0 && summary_.messages > 0 &&
          std::chrono::duration<double>(now - last_arrival_).count() >= options_.idle_timeout_s)
        break;
      continue;
    }
    onMessage(*message, now);
  }
  finish();
}

void RecordNode::onMessage(const msg::TrackFrame& message, Clock::time_point now) {
  if (summary_.messages++ == 0) first_arrival_ = now;
  last_arrival_ = now;
  if (options_.latency && !message.end_of_stream()) {
    latencies_.add(dds::latencyUs(message.stamp_ns(), now));
  }
  if (options_.echo) {
    if (message.end_of_stream())
      std::printf("%s %lld end_of_stream\n", message.stream().c_str(), static_cast<long long>(message.frame()));
    else
      std::printf("%s %lld %zu %.1f\n", message.stream().c_str(), static_cast<long long>(message.frame()),
                  message.tracks().size(), static_cast<double>(message.timings().total_us()));
    std::fflush(stdout);
  }
  // A stream's frames stay in arrival order: behind a waiting frame, the next ones wait too.
  if (waiting_.count(message.stream()) == 0) {
    if (const ClassNames* classes = classesOf(message)) {
      record(message, *classes);
      return;
    }
  }
  await(message);
}

const ClassNames* RecordNode::classesOf(const msg::TrackFrame& message) const {
  if (options_.format == app::ResultFormat::Mot) return &no_classes_;
  const auto it = tables_.find(message.config_fingerprint());
  if (it != tables_.end()) return &it->second;
  // No row, no class name needed (e.g. a frame before any track is confirmed).
  for (const msg::Track& t : message.tracks())
    if (t.reported()) return nullptr;
  return &no_classes_;
}

void RecordNode::takeConfigurations(std::chrono::milliseconds timeout) {
  bool added = false;
  for (auto m = configs_->take(timeout); m; m = configs_->take(std::chrono::nanoseconds(0))) {
    if (!tables_.try_emplace(m->fingerprint(), m->class_names()).second) continue;
    table_order_.push_back(m->fingerprint());
    ++summary_.configurations;
    added = true;
    if (table_order_.size() > kMaxConfigurations) {
      tables_.erase(table_order_.front());
      table_order_.pop_front();
    }
  }
  if (!added || unconfigured_.empty()) return;
  // In arrival order; those still without a configuration, and every later frame of their
  // stream, keep waiting.
  std::deque<msg::TrackFrame> waiting;
  waiting.swap(unconfigured_);
  std::set<std::string> blocked;
  for (msg::TrackFrame& m : waiting) {
    const ClassNames* classes = blocked.count(m.stream()) == 0 ? classesOf(m) : nullptr;
    if (classes) {
      unwait(m.stream());
      record(m, *classes);
    } else {
      blocked.insert(m.stream());
      unconfigured_.push_back(std::move(m));
    }
  }
}

void RecordNode::await(const msg::TrackFrame& message) {
  unconfigured_.push_back(message);
  ++waiting_[message.stream()];
  if (unconfigured_.size() <= kMaxUnconfigured) return;
  giveUp(unconfigured_.front(), std::to_string(kMaxUnconfigured) + " frames waited for theirs");
  unwait(unconfigured_.front().stream());
  unconfigured_.pop_front();
}

void RecordNode::unwait(const std::string& stream) {
  const auto it = waiting_.find(stream);
  if (it != waiting_.end() && --it->second == 0) waiting_.erase(it);
}

void RecordNode::giveUp(const msg::TrackFrame& message, const std::string& when) {
  ++summary_.unconfigured;
  // One line per configuration (the count is in the summary), from a bounded set.
  if (given_up_.size() < kMaxConfigurations && given_up_.insert(message.config_fingerprint()).second)
    log_ << "cort-record: warning: " << message.stream() << " frame " << message.frame() << ": no "
         << dds::topic::kTrackerConfig << " with fingerprint " << config::formatFingerprint(message.config_fingerprint())
         << " arrived (" << when << "), so its class names are unknown: not written, counted as unconfigured"
            " (is its cort-tracker on this domain?)\n";
}

void RecordNode::record(const msg::TrackFrame& message, const ClassNames& classes) {
  try {
    dds::validate(message);  // what toFrameResult checks, without its FrameResult
    tracks_.clear();
    reported_.clear();
    for (const msg::Track& t : message.tracks()) {
      tracks_.push_back(dds::toTrackReport(t));
      reported_.push_back(t.reported());
    }
    writer_.check(tracks_, reported_, classes);
  } catch (const std::exception& e) {
    ++summary_.invalid;
    log_ << "cort-record: warning: skipping message (" << message.stream() << "): " << e.what() << "\n";
    return;
  }
  if (message.end_of_stream()) {
    // The run's last message (its tracks, all Deleted, are no rows): the file is complete.
    const auto it = streams_.find(message.stream());
    if (it != streams_.end()) close(it, FileEnd::EndOfStream);
    return;
  }
  if (StreamFile* s = fileFor(message)) write(*s, message.frame(), classes);
}

RecordNode::StreamFile* RecordNode::fileFor(const msg::TrackFrame& message) {
  const std::string& stream = message.stream();
  auto it = streams_.find(stream);
  if (it != streams_.end()) {
    StreamFile& s = it->second;
    if (s.run == message.run() && message.frame() == s.last) {
      ++summary_.repeated;
      log_ << "cort-record: warning: " << stream << " frame " << message.frame() << " repeated, ignored\n";
      return nullptr;
    }
    if (s.run == message.run() && message.frame() > s.last) return &s;
    close(it, FileEnd::Restart);  // a new run, or a restarted tracker
  }
  StreamFile s;
  s.index = runs_.start(stream);
  s.name = s.index == 0 ? stream : stream + "+" + std::to_string(s.index + 1);
  const fs::path path = runFile(options_.output, stream, s.index);
  s.key = path.string();
  s.file = &writer_.file(s.key, path);
  s.run = message.run();
  s.last = message.frame();
  return &streams_.insert_or_assign(stream, std::move(s)).first->second;
}

// Frames are written, and their tracks counted, in arrival order, which is the tracker's order:
// a track's Deleted report follows its last reported frame, which keeps the id count bounded.
void RecordNode::write(StreamFile& s, std::int64_t frame, const ClassNames& classes) {
  // (frame > s.last first: then s.last + 1 cannot overflow.)
  if (s.file->frames() > 0 && frame > s.last && frame != s.last + 1) {
    const FrameGap gap{s.name, s.last + 1, frame - 1};
    ++s.gaps;
    s.missing_frames += gap.size();
    ++summary_.gaps;
    summary_.missing_frames += gap.size();
    if (summary_.gaps == 1 || gap.size() > summary_.largest_gap.size()) summary_.largest_gap = gap;
  }
  s.file->writeFrame(frame, tracks_, reported_, classes);
  s.last = frame;
  ++summary_.frames;
}

void RecordNode::close(Streams::iterator stream, FileEnd why) {
  StreamFile& s = stream->second;
  const app::ResultFile file = writer_.release(s.key);  // flushed and closed
  ++(why == FileEnd::EndOfStream ? summary_.closed_end_of_stream
                                 : why == FileEnd::Restart ? summary_.closed_restart : summary_.closed_exit);
  summary_.tracks += file.tracks();
  if (summary_.streams.size() < kMaxListedFiles) {
    summary_.streams.push_back(
        {s.name, file.frames(), file.rows(), file.tracks(), file.path(), stream->first, s.run, why, s.gaps, s.missing_frames});
  } else {
    ++summary_.files_not_listed;
  }
  runs_.ended(stream->first, s.index + 1);
  streams_.erase(stream);
}

void RecordNode::finish() {
  // Frames still waiting for their configuration get a last, bounded chance.
  for (auto deadline = Clock::now() + kConfigurationGrace; !unconfigured_.empty() && Clock::now() < deadline;)
    takeConfigurations(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  for (const msg::TrackFrame& m : unconfigured_) giveUp(m, "by the end of the recording");
  unconfigured_.clear();
  waiting_.clear();
  while (!streams_.empty()) close(streams_.begin(), FileEnd::Exit);
  writer_.close();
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
  if (summary_.unconfigured > 0)
    log_ << "cort-record: warning: " << summary_.unconfigured << " frames not written: their tracker's "
         << dds::topic::kTrackerConfig << " never arrived\n";
  if (summary_.lost > 0)
    log_ << "cort-record: warning: " << summary_.lost
         << " messages lost before they reached the recorder (it fell a whole history behind the tracker;"
            " run cort-tracker --lossless to make the tracker wait)\n";
}

void printSummary(const RecordSummary& s, bool quiet, std::FILE* out) {
  for (const auto& f : s.streams)
    if (!quiet)
      std::fprintf(out, "%s: %llu frames, %llu rows, %llu tracks -> %s\n", f.stream.c_str(),
                   static_cast<unsigned long long>(f.frames), static_cast<unsigned long long>(f.rows),
                   static_cast<unsigned long long>(f.tracks), f.output.c_str());
  std::fprintf(out, "recorded %llu messages, %zu streams, %llu tracks%s%s\n",
               static_cast<unsigned long long>(s.messages), s.streams.size(), static_cast<unsigned long long>(s.tracks),
               s.invalid ? (", " + std::to_string(s.invalid) + " invalid skipped").c_str() : "",
               s.unconfigured ? (", " + std::to_string(s.unconfigured) + " without configuration").c_str() : "");
  if (s.gaps > 0)
    std::fprintf(out, "%llu gaps in the frame numbers, %llu frames missing; the largest: %s frames %lld to %lld\n",
                 static_cast<unsigned long long>(s.gaps), static_cast<unsigned long long>(s.missing_frames),
                 s.largest_gap.stream.c_str(), static_cast<long long>(s.largest_gap.first),
                 static_cast<long long>(s.largest_gap.last));
  if (s.repeated > 0) std::fprintf(out, "%llu repeated frames ignored\n", static_cast<unsigned long long>(s.repeated));
  if (s.latency_measured)
    std::fprintf(out, "latency us: p50 %.1f p99 %.1f max %.1f (%llu messages, %.0f messages/s)\n", s.latency_p50_us,
                 s.latency_p99_us, s.latency_max_us, static_cast<unsigned long long>(s.latency_count), s.arrival_fps);
  std::fflush(out);
}

nlohmann::json toJson(const RecordSummary& summary) {
  nlohmann::json j{{"domain", summary.domain},
                   {"messages", summary.messages},
                   {"frames", summary.frames},
                   {"invalid", summary.invalid},
                   {"unconfigured", summary.unconfigured},
                   {"configurations", summary.configurations},
                   {"repeated", summary.repeated},
                   {"gaps", summary.gaps},
                   {"missing_frames", summary.missing_frames},
                   {"closed_end_of_stream", summary.closed_end_of_stream},
                   {"closed_restart", summary.closed_restart},
                   {"closed_exit", summary.closed_exit},
                   {"files_not_listed", summary.files_not_listed},
                   {"tracks", summary.tracks},
                   {"stream_count", summary.streams.size()},
                   {"streams", nlohmann::json::object()},
                   {"arrival_span_s", summary.arrival_span_s},
                   {"arrival_fps", summary.arrival_fps},
                   {"dropped", summary.dropped},
                   {"lost", summary.lost}};
  if (summary.gaps > 0)
    j["largest_gap"] = {{"stream", summary.largest_gap.stream},
                        {"first", summary.largest_gap.first},
                        {"last", summary.largest_gap.last}};
  for (const auto& s : summary.streams)
    j["streams"][s.stream] = {{"frames", s.frames}, {"rows", s.rows},     {"tracks", s.tracks},
                              {"output", s.output}, {"stream", s.source}, {"run", s.run},
                              {"closed", toString(s.closed)}, {"gaps", s.gaps}, {"missing_frames", s.missing_frames}};
  if (summary.latency_measured)
    j["latency_us"] = {{"p50", summary.latency_p50_us}, {"p99", summary.latency_p99_us},
                       {"max", summary.latency_max_us}, {"mean", summary.latency_mean_us},
                       {"count", summary.latency_count}};
  return j;
}

}  // namespace cort::tools
