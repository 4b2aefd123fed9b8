#include "record_node.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/stamp.hpp"
#include "cort/dds/tracker_configuration.hpp"

namespace fs = std::filesystem;

namespace cort::tools {

namespace {

using namespace std::chrono_literals;

const std::string& createdFolder(const std::string& folder) {
  fs::create_directories(folder);
  return folder;
}

// The `index`-th file (0-based) of `stream`: OUT/S.txt, then OUT/S+2.txt, OUT/S+3.txt...
// (app::resultFileName; S is the stream's injective encoding, which never holds a '+', so
// "S+2.txt" is no stream's first file).
fs::path runFile(const std::string& folder, const std::string& stream, std::uint32_t index) {
  return fs::path(folder) / app::resultFileName(stream, index);
}

}  // namespace

const char* toString(FileEnd end) {
  switch (end) {
    case FileEnd::EndOfStream: return "end_of_stream";
    case FileEnd::Restart: return "restart";
    case FileEnd::Idle: return "idle";
    case FileEnd::Exit: return "exit";
  }
  return "exit";
}

RecordNode::RecordNode(RecordNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log ? *options_.log : std::cerr),
      // No class table nor output policy of its own: each frame's come from its tracker.
      writer_(createdFolder(options_.output), options_.format, ClassNames(), OutputParams()),
      participant_("cort-record", options_.domain, options_.security),
      warnings_(log_, "cort-record: warning: ") {
  if (options_.limits.max_streams < 1 || options_.limits.max_streams > app::StreamLimits::kMaxMaxStreams)
    throw std::invalid_argument("max_streams must be 1.." + std::to_string(app::StreamLimits::kMaxMaxStreams));
  health_ = std::make_unique<dds::HealthPublisher>(participant_, "cort-record", options_.health_period_s);
  // The configurations first: TRANSIENT_LOCAL brings those of trackers already running.
  configs_ = std::make_unique<ConfigReader>(participant_, dds::topic::kTrackerConfig, dds::trackerConfigQos(), 64);
  // A deep queue: the listener never blocks, and a recorder must not drop what DDS delivered.
  if (options_.topic != dds::topic::kTracks && options_.topic != dds::topic::kRefinedTracks)
    throw std::invalid_argument("topic must be " + std::string(dds::topic::kTracks) + " or " +
                                dds::topic::kRefinedTracks + ", not '" + options_.topic + "'");
  reader_ = std::make_unique<TracksReader>(participant_, options_.topic,
                                           dds::tracksQos().withMaxStreams(static_cast<std::int32_t>(options_.limits.max_streams)),
                                           1u << 16);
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
    auto received = reader_->takeReceived(100ms);
    auto now = Clock::now();
    // What is queued already, up to a batch, then one flush for all of it: a SIGKILL loses only
    // what is still in flight, and a busy recorder does not pay a write per frame.
    for (int n = 0; received && !finished(); ++n) {
      onMessage(std::move(*received), now);
      health_->addLatency(std::chrono::duration<double, std::micro>(Clock::now() - now).count());
      if (n + 1 >= kBatch) break;
      received = reader_->takeReceived(std::chrono::nanoseconds(0));
      now = Clock::now();
    }
    flush();
    giveUpWaiting(now);
    closeIdleFiles(now);
    reportDdsRejections();
    health_->poll([this] { return healthFigures(); });
    if (options_.idle_timeout_s > 0 && summary_.messages > 0 &&
        std::chrono::duration<double>(now - last_arrival_).count() >= options_.idle_timeout_s)
      break;
  }
  finish();
}

void RecordNode::onMessage(Received&& received, Clock::time_point now) {
  const msg::TrackFrame& message = received.sample;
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
  if (waiting_.count(message.stream().to_string()) == 0) {
    if (const ClassNames* classes = classesOf(message)) {
      record(received, *classes, now);
      return;
    }
  }
  await(std::move(received), now);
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
    if (tables_.count(m->fingerprint()) != 0) continue;
    std::optional<ClassNames> classes;
    try {
      dds::validate(*m);  // bounded before use: a hostile table must not stop the recorder
      classes.emplace(m->class_names());  // throws for an empty or a repeated name
    } catch (const std::invalid_argument& e) {
      const std::uint64_t n = ++summary_.invalid_configurations;
      if ((n & (n - 1)) == 0)
        log_ << "cort-record: warning: ignored: " << e.what() << " (" << n << " so far)\n";
      continue;
    }
    tables_.emplace(m->fingerprint(), std::move(*classes));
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
  std::deque<Unconfigured> waiting;
  waiting.swap(unconfigured_);
  std::set<std::string> blocked;
  const auto now = Clock::now();
  for (Unconfigured& u : waiting) {
    const msg::TrackFrame& m = u.received.sample;
    const std::string stream = m.stream().to_string();
    const ClassNames* classes = blocked.count(stream) == 0 ? classesOf(m) : nullptr;
    if (classes) {
      unwait(stream);
      record(u.received, *classes, now);
    } else {
      blocked.insert(stream);
      unconfigured_.push_back(std::move(u));
    }
  }
}

void RecordNode::await(Received&& received, Clock::time_point now) {
  ++waiting_[received.sample.stream().to_string()];
  unconfigured_.push_back({std::move(received), now});
  if (unconfigured_.size() <= kMaxUnconfigured) return;
  giveUp(unconfigured_.front().received.sample, std::to_string(kMaxUnconfigured) + " frames waited for theirs");
  unwait(unconfigured_.front().received.sample.stream().to_string());
  unconfigured_.pop_front();
}

void RecordNode::giveUpWaiting(Clock::time_point now) {
  // Arrival order: the oldest first.
  while (!unconfigured_.empty() && now - unconfigured_.front().since >= kConfigurationWait) {
    const msg::TrackFrame& m = unconfigured_.front().received.sample;
    giveUp(m, "within " + std::to_string(kConfigurationWait.count()) + " ms");
    unwait(m.stream().to_string());
    unconfigured_.pop_front();
  }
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

void RecordNode::record(const Received& received, const ClassNames& classes, Clock::time_point now) {
  const msg::TrackFrame& message = received.sample;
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
    warnings_.print("invalid", [&] {
      return "skipping message (" + dds::printable(message.stream().c_str()) + " frame " + std::to_string(message.frame()) + "): " + e.what();
    });
    return;
  }
  if (message.end_of_stream()) {
    // The run's last message (its tracks, all Deleted, are no rows): the file is complete.
    const auto it = streams_.find(FileKey(message.stream().to_string(), received.writer));
    if (it != streams_.end()) close(it, FileEnd::EndOfStream);
    return;
  }
  if (StreamFile* s = fileFor(received, now)) write(*s, message.frame(), classes);
}

RecordNode::StreamFile* RecordNode::fileFor(const Received& received, Clock::time_point now) {
  const msg::TrackFrame& message = received.sample;
  const std::string stream = message.stream().to_string();
  FileKey key(stream, received.writer);
  auto it = streams_.find(key);
  if (it != streams_.end()) {
    StreamFile& s = it->second;
    s.last_arrival = now;
    if (s.run == message.run() && message.frame() == s.last) {
      ++summary_.repeated;
      warnings_.print("repeated", [&] { return stream + " frame " + std::to_string(message.frame()) + " repeated, ignored"; });
      return nullptr;
    }
    if (s.run == message.run() && message.frame() > s.last) return &s;
    close(it, FileEnd::Restart);  // a new run, or the tracker's frame numbers went back
  }
  if (streams_.size() >= options_.limits.max_streams) {
    ++summary_.refused_frames;
    if (refused_names_.insert(stream)) ++summary_.refused_streams;
    warnings_.print("refused_stream", [&] {
      return "refused: " + std::string(dds::topic::kTracks) + " stream '" + stream + "' frame " +
             std::to_string(message.frame()) + ": not written, " + std::to_string(streams_.size()) +
             " files are open, the limit (--max-streams); an idle one closes after " +
             app::formatSeconds(options_.limits.idle_timeout_s) + " s (--stream-timeout) (counted: refused_frames)";
    });
    return nullptr;
  }
  refused_names_.erase(stream);
  StreamIndex& index = indices_[stream];
  if (index.open++ == 0) index.next = runs_.start(stream);
  StreamFile s;
  s.index = index.next++;
  try {
    s.name = app::resultFileStem(stream, s.index);
    const fs::path path = runFile(options_.output, stream, s.index);
    s.key = path.string();
    s.file = &writer_.file(s.key, path);
  } catch (const std::exception& e) {
    // This stream only: the others keep recording. Its next frame tries again.
    --index.next;
    if (--index.open == 0) {
      runs_.ended(stream, index.next);
      indices_.erase(stream);
    }
    const std::uint64_t n = ++summary_.unrecordable;
    if ((n & (n - 1)) == 0)  // the 1st, 2nd, 4th...: a stream that can never be recorded fills no log
      log_ << "cort-record: warning: " << dds::topic::kTracks << " stream '" << dds::printable(stream) << "' frame "
           << message.frame() << ": cannot be recorded (" << e.what() << "); not written, counted as unrecordable ("
           << n << " so far)\n";
    return nullptr;
  }
  s.run = message.run();
  s.last = message.frame();
  s.last_arrival = now;
  return &streams_.emplace(std::move(key), std::move(s)).first->second;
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
  s.dirty = true;
  ++summary_.frames;
}

void RecordNode::flush() {
  for (auto& [key, s] : streams_)
    if (s.dirty) {
      s.file->flush();
      s.dirty = false;
    }
}

void RecordNode::closeIdleFiles(Clock::time_point now) {
  if (!options_.limits.expires() || now < next_idle_check_) return;
  const auto timeout = options_.limits.idleTimeout();
  next_idle_check_ = now + std::min<Clock::duration>(timeout / 4, 100ms);
  for (auto it = streams_.begin(); it != streams_.end();) {
    const auto next = std::next(it);
    // A stream whose frames wait for their configuration is not idle.
    if (now - it->second.last_arrival >= timeout && waiting_.count(it->first.first) == 0) {
      warnings_.print("idle", [&] {
        return it->second.name + ": no frame for " + app::formatSeconds(options_.limits.idle_timeout_s) +
               " s, file closed (" + it->second.key + "; its tracker went without ending the run)";
      });
      close(it, FileEnd::Idle);
    }
    it = next;
  }
}

void RecordNode::reportDdsRejections() {
  const std::uint64_t rejected = reader_->rejectedByInstanceLimit();
  if (rejected == dds_rejected_reported_) return;
  const std::uint64_t added = rejected - dds_rejected_reported_;
  dds_rejected_reported_ = rejected;
  warnings_.print("dds_rejected", [&] {
    return std::to_string(added) + " " + dds::topic::kTracks +
           " sample(s) of new streams dropped by DDS before the recorder saw them: the reader's instance table is "
           "full (" + std::to_string(reader_->maxInstances()) +
           " instances, held by trackers that never unregister the streams they stopped) (counted: dds_rejected)";
  });
}

void RecordNode::close(Streams::iterator stream, FileEnd why) {
  StreamFile& s = stream->second;
  const std::string& name = stream->first.first;
  const app::ResultFile file = writer_.release(s.key);  // flushed and closed
  switch (why) {
    case FileEnd::EndOfStream: ++summary_.closed_end_of_stream; break;
    case FileEnd::Restart: ++summary_.closed_restart; break;
    case FileEnd::Idle: ++summary_.closed_idle; break;
    case FileEnd::Exit: ++summary_.closed_exit; break;
  }
  summary_.tracks += file.tracks();
  if (summary_.streams.size() < kMaxListedFiles) {
    summary_.streams.push_back(
        {s.name, file.frames(), file.rows(), file.tracks(), file.path(), name, s.run, why, s.gaps, s.missing_frames});
  } else {
    ++summary_.files_not_listed;
  }
  const auto index = indices_.find(name);
  if (--index->second.open == 0) {
    runs_.ended(name, index->second.next);
    indices_.erase(index);
  }
  streams_.erase(stream);
}

dds::HealthFigures RecordNode::healthFigures() const {
  dds::HealthFigures f;
  f.frames = summary_.frames;
  f.dropped = reader_->dropped();
  f.lost = reader_->lost();
  f.invalid = summary_.invalid + summary_.refused_frames + summary_.unrecordable + summary_.invalid_configurations +
              reader_->refused() + configs_->refused();
  return f;
}

void RecordNode::finish() {
  // Frames still waiting for their configuration get a last, bounded chance.
  for (auto deadline = Clock::now() + kConfigurationGrace; !unconfigured_.empty() && Clock::now() < deadline;)
    takeConfigurations(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  for (const Unconfigured& u : unconfigured_) giveUp(u.received.sample, "by the end of the recording");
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
  summary_.refused = reader_->refused() + configs_->refused();
  summary_.dds_rejected = reader_->rejectedByInstanceLimit();
  summary_.log_lines_held_back = warnings_.heldBack();
  summary_.latency_measured = options_.latency;
  summary_.latency_p50_us = latencies_.percentile(50);
  summary_.latency_p99_us = latencies_.percentile(99);
  summary_.latency_max_us = latencies_.max();
  summary_.latency_mean_us = latencies_.mean();
  summary_.latency_count = latencies_.count();
  health_->stop(healthFigures());
  if (summary_.dropped > 0) log_ << "cort-record: warning: " << summary_.dropped << " messages dropped\n";
  if (summary_.refused > 0)
    log_ << "cort-record: warning: " << summary_.refused
         << " samples refused: they did not deserialize or did not fit their type (e.g. a stream name longer than "
         << dds::kMaxStreamName << " bytes)\n";
  if (summary_.unrecordable > 0)
    log_ << "cort-record: warning: " << summary_.unrecordable << " frames not written: their stream's file cannot be made\n";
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
  std::fprintf(out, "recorded %llu messages, %zu streams, %llu tracks%s%s%s%s\n",
               static_cast<unsigned long long>(s.messages), s.streams.size(), static_cast<unsigned long long>(s.tracks),
               s.invalid ? (", " + std::to_string(s.invalid) + " invalid skipped").c_str() : "",
               s.unconfigured ? (", " + std::to_string(s.unconfigured) + " without configuration").c_str() : "",
               s.refused ? (", " + std::to_string(s.refused) + " refused samples").c_str() : "",
               s.unrecordable ? (", " + std::to_string(s.unrecordable) + " unrecordable").c_str() : "");
  if (s.gaps > 0)
    std::fprintf(out, "%llu gaps in the frame numbers, %llu frames missing; the largest: %s frames %lld to %lld\n",
                 static_cast<unsigned long long>(s.gaps), static_cast<unsigned long long>(s.missing_frames),
                 s.largest_gap.stream.c_str(), static_cast<long long>(s.largest_gap.first),
                 static_cast<long long>(s.largest_gap.last));
  if (s.repeated > 0) std::fprintf(out, "%llu repeated frames ignored\n", static_cast<unsigned long long>(s.repeated));
  if (s.refused_frames > 0)
    std::fprintf(out, "%llu frames of %llu streams refused: --max-streams files were open\n",
                 static_cast<unsigned long long>(s.refused_frames), static_cast<unsigned long long>(s.refused_streams));
  if (s.dds_rejected > 0)
    std::fprintf(out, "%llu samples dropped by DDS: its instance table was full\n",
                 static_cast<unsigned long long>(s.dds_rejected));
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
                   {"closed_idle", summary.closed_idle},
                   {"closed_exit", summary.closed_exit},
                   {"files_not_listed", summary.files_not_listed},
                   {"refused_frames", summary.refused_frames},
                   {"refused_streams", summary.refused_streams},
                   {"dds_rejected", summary.dds_rejected},
                   {"log_lines_held_back", summary.log_lines_held_back},
                   {"tracks", summary.tracks},
                   {"stream_count", summary.streams.size()},
                   {"streams", nlohmann::json::object()},
                   {"arrival_span_s", summary.arrival_span_s},
                   {"arrival_fps", summary.arrival_fps},
                   {"dropped", summary.dropped},
                   {"lost", summary.lost},
                   {"refused", summary.refused},
                   {"unrecordable", summary.unrecordable},
                   {"invalid_configurations", summary.invalid_configurations}};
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
