#include "tracker_node.hpp"


#include <algorithm>
#include <thread>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "cort/config/presets.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/tracker/lazy_reid.hpp"

namespace cort::service {

namespace {

// Longest single wait on a queue: bounds how late a shutdown request or the idle timeout is seen.
constexpr auto kPollSlice = std::chrono::milliseconds(100);
// While frames wait for embeddings we block on the embeddings queue, and look at the detections
// queue at least this often (other streams' frames must not wait for one stream's embeddings).
constexpr auto kJoinSlice = std::chrono::milliseconds(2);
// Messages taken from one queue per loop iteration before the joiner gets to release frames.
constexpr int kDrainBatch = 64;
constexpr std::size_t kQueueCapacity = 1024;

// A class table as "[a, b, c]" (the first 16 names).
std::string tableText(const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 16;  // a received table may hold 4096 names: the line stays short
  std::string text = "[";
  for (std::size_t i = 0; i < names.size() && i < kShown; ++i) text += (i > 0 ? ", " : "") + names[i];
  if (names.size() > kShown) text += ", ... (" + std::to_string(names.size()) + " names)";
  return text + "]";
}

// Whether class id i of `names` is class i of `classes`, for every i (names compared
// case-insensitively, as ClassNames::find does).
bool sameTable(const ClassNames& classes, const std::vector<std::string>& names) {
  if (names.size() != classes.size()) return false;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (classes.find(names[i]) != static_cast<ClassId>(i)) return false;
  return true;
}

// " (-c <preset>)" for a compiled-in preset whose classes are `names`, else "".
std::string presetWithTable(const std::vector<std::string>& names) {
  for (const std::string& preset : config::presetNames()) {
    const ClassNames classes(config::parseConfig(*config::presetYaml(preset), "preset " + preset).tracker.classes);
    if (sameTable(classes, names)) return " (-c " + preset + ")";
  }
  return "";
}

}  // namespace

// --- TrackerNode ---------------------------------------------------------------------------------

TrackerNode::TrackerNode(TrackerNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log != nullptr ? *options_.log : std::cerr),
      pool_(resolveThreadCount(options_.config.threads)),
      participant_("cort-tracker", options_.domain, options_.security),
      // Lazy re-ID asks for embeddings after stage 1 instead of joining them on arrival.
      joiner_(options_.expect_embeddings && options_.config.reid.mode != ReidMode::Lazy, options_.join_wait),
      errors_(log_, "cort-tracker: skipped: ", options_.log_burst) {
  static_assert(app::StreamLimits::kDefaultMaxStreams == static_cast<std::size_t>(dds::kDefaultMaxStreams),
                "one default stream limit");
  if (options_.limits.max_streams < 1 || options_.limits.max_streams > app::StreamLimits::kMaxMaxStreams)
    throw std::invalid_argument("max_streams must be 1.." + std::to_string(app::StreamLimits::kMaxMaxStreams));
  if (options_.max_frame_gap < 1) throw std::invalid_argument("max_frame_gap must be at least 1");
  validate(options_.config);
  classes_ = ClassNames(options_.config.classes);
  config_fingerprint_ = dds::pipelineFingerprint(options_.config, options_.mode);
  lazy_ = options_.expect_embeddings && options_.config.reid.mode == ReidMode::Lazy;
  if (lazy_)
    requests_ = std::make_unique<RequestsWriter>(
        participant_, dds::topic::kEmbeddingRequests,
        dds::embeddingRequestsQos().withMaxStreams(static_cast<std::int32_t>(2 * options_.limits.max_streams)));
  // Writers first: a subscriber that matched cort/tracks before the first detection arrives
  // gets every frame.
  // (cort/tracks/refined: the same QoS.)
  const auto tracks_qos =
      dds::tracksQos(options_.lossless ? dds::SlowReader::BlocksWriter : dds::SlowReader::LosesOldest)
          .withMaxStreams(writerStreams());
  tracks_ = std::make_unique<TracksWriter>(participant_, dds::topic::kTracks, tracks_qos);
  if (options_.fixed_lag) refined_ = std::make_unique<TracksWriter>(participant_, dds::topic::kRefinedTracks, tracks_qos);
  status_ = std::make_unique<StatusWriter>(participant_, dds::topic::kSolverStatus, dds::solverStatusQos());
  health_ = std::make_unique<dds::HealthPublisher>(participant_, "cort-tracker", options_.health_period_s);
  publishConfiguration();
  if (!options_.remote_groups.empty()) {
    const ClassGroups groups = makeClassGroups(options_.config, classes_);
    std::string names;
    std::set<std::string> group_names;
    for (const ClassGroup& g : groups.groups()) {
      names += (names.empty() ? "" : ", ") + g.name;
      group_names.insert(g.name);
    }
    remote_stats_ = std::make_unique<RemoteStats>();
    remote_stats_->log = &log_;
    RemoteStats* stats = remote_stats_.get();
    monitor_ = std::make_unique<SolverMonitor>(participant_, config_fingerprint_, std::move(group_names),
                                               [stats](const std::string& line) { stats->print(line); });
    const bool all = options_.remote_groups.size() == 1 && options_.remote_groups[0] == "all";
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (all) links_[g] = nullptr;
    if (!all) {
      for (const std::string& name : options_.remote_groups) {
        std::size_t g = 0;
        while (g < groups.size() && groups.groups()[g].name != name) ++g;
        if (g == groups.size())
          throw std::invalid_argument("--remote-groups: no class group '" + name + "' (groups: " + names + ")");
        links_[g] = nullptr;
      }
    }
    for (auto& [g, link] : links_)
      link = std::make_unique<GroupLink>(participant_, groups.groups()[g].name, *monitor_, options_.wait_mode,
                                         writerStreams(), options_.state_recovery);
  }
  announceSolvers();
}

std::vector<std::string> TrackerNode::remoteGroups() const {
  std::vector<std::string> names;
  for (const auto& [g, link] : links_) names.push_back(link->group());
  return names;
}

TrackerNode::~TrackerNode() {
  // Endpoints before the participant (they are members declared after it, but be explicit about
  // the order: readers first so no listener pushes into a queue that is going away).
  embeddings_.reset();
  detections_.reset();
  links_.clear();
  monitor_.reset();
  status_.reset();
  config_writer_.reset();
  tracks_.reset();
}

void TrackerNode::publishConfiguration() {
  // Once, before any input is subscribed: TRANSIENT_LOCAL keeps the sample for solvers and
  // recorders that start later.
  config_writer_ = std::make_unique<ConfigWriter>(participant_, dds::topic::kTrackerConfig, dds::trackerConfigQos());
  const msg::TrackerConfiguration message =
      dds::toConfigurationMessage(dds::pipelineConfig(options_.config, options_.mode), dds::processId());
  if (!config_writer_->write(message))
    log_ << "cort-tracker: warning: cannot publish " << dds::topic::kTrackerConfig << "\n";
}

bool TrackerNode::checkClassTable(StreamState& s, const msg::DetectionFrame& message) {
  const auto& names = message.class_names();
  // Empty: the publisher uses the tracker's classes (a third party that knows no table).
  if (names.empty()) return true;
  // The hot path: the table the stream sent last time, compared without building anything.
  if (names != s.class_table) {
    s.class_table = names;
    s.class_table_matches = sameTable(classes_, names);
  }
  if (s.class_table_matches) return true;
  ++invalid_frames_;
  ++class_table_mismatches_;
  if (!s.class_table_reported) {
    s.class_table_reported = true;
    log_ << "cort-tracker: error: " << dds::topic::kDetections << " stream '" << message.stream() << "' frame "
         << message.frame() << ": class table " << tableText(names) << " differs from the tracker's "
         << tableText(classes_.names()) << "; run cort-tracker with the publisher's configuration"
         << presetWithTable(names) << "; frames with this table are rejected and counted (invalid_frames)\n";
    log_.flush();
  }
  return false;
}

void TrackerNode::announceSolvers() {
  // Threads mode: every group is solved in this process. solver_id "<host>:<pid>:<group>".
  const ClassGroups groups = makeClassGroups(options_.config, classes_);
  const std::string host = dds::hostName();
  const std::string prefix = dds::processId() + ":";
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const ClassGroup& g = groups.groups()[i];
    if (links_.count(i) != 0) continue;  // announced by its cort-solver
    msg::SolverStatus status;
    dds::checkProcessKey(prefix + g.name, "solver_id");  // a key longer than its bound would be truncated
    status.solver_id(prefix + g.name);
    status.group(g.name);
    status.host(host);
    status.config_fingerprint(config_fingerprint_);
    status.frames_solved(0);
    status.active(true);
    if (!status_->write(status)) log_ << "cort-tracker: warning: cannot publish " << dds::topic::kSolverStatus << " for "
                                       << status.solver_id() << "\n";
  }
}

void TrackerNode::onDetections(const msg::DetectionFrame& message, Clock::time_point now) {
  if (message.end_of_stream()) {
    // No detections needed (any are not tracked): the run ends.
    if (message.stream().size() == 0) {
      error(invalid_frames_, std::string(dds::topic::kDetections) + " frame " + std::to_string(message.frame()) +
                                 ": end_of_stream with an empty stream");
      return;
    }
    endRun(message.stream().to_string(), message.stamp_ns(), RunEnd::EndOfStream);
    return;
  }
  Frame frame;
  try {
    frame = dds::toFrame(message);  // validates
  } catch (const std::invalid_argument& e) {
    error(invalid_frames_, std::string(e.what()) + " (stream '" + dds::printable(message.stream().c_str()) + "')");
    return;
  }
  StreamState* s = runOf(message, now);
  if (s == nullptr) return;  // dropped: counted and logged
  s->last_input = now;
  s->last_stamp_ns = message.stamp_ns();
  if (!checkClassTable(*s, message)) return;
  s->stamps.push_back({message.frame(), message.stamp_ns(),
                       s->clock.advance(message.frame(), message.stamp_ns(), message.frame_rate())});
  joiner_.addDetections(message.stream().to_string(), std::move(frame), now);
}

TrackerNode::StreamState* TrackerNode::streamState(const std::string& stream, const char* topic, std::int64_t frame,
                                                   Clock::time_point now) {
  const auto it = streams_.find(stream);
  if (it != streams_.end()) return &it->second;
  if (streams_.size() >= options_.limits.max_streams) {
    if (refused_names_.insert(stream)) ++refused_streams_;
    error(refused_frames_, "refused_stream", [&] {
      return std::string(topic) + " stream '" + stream + "' frame " + std::to_string(frame) +
             ": refused, this tracker holds its limit of " + std::to_string(options_.limits.max_streams) +
             " streams (--max-streams)" +
             (options_.limits.expires()
                  ? "; a stream expires after " + app::formatSeconds(options_.limits.idle_timeout_s) +
                        " s without input (--stream-timeout), then this one is admitted"
                  : std::string("; streams never expire (--stream-timeout 0)")) +
             " (counted: refused_frames, refused_streams)";
    });
    return nullptr;
  }
  StreamState& s = streams_.try_emplace(stream).first->second;
  s.run = ended_runs_.start(stream);
  s.last_input = now;
  refused_names_.erase(stream);  // refused again later: counted again
  streams_peak_ = std::max(streams_peak_, streams_.size());
  return &s;
}

TrackerNode::StreamState* TrackerNode::runOf(const msg::DetectionFrame& message, Clock::time_point now) {
  const std::string stream = message.stream().to_string();
  const std::int64_t frame = message.frame();
  const auto it = streams_.find(stream);
  if (it == streams_.end()) return streamState(stream, dds::topic::kDetections, frame, now);
  const TrackingClock& clock = it->second.clock;
  if (!clock.started()) return &it->second;
  const std::int64_t last = clock.lastNumber();
  if (frame == last) {
    error(duplicate_frames_, "duplicate_frame", [&] {
      return std::string(dds::topic::kDetections) + " stream '" + stream + "' frame " + std::to_string(frame) +
             ": the run's last frame number again, dropped (counted: duplicate_frames)";
    });
    return nullptr;
  }
  if (frame < last) {
    endRun(stream, message.stamp_ns(), RunEnd::Restart, frame);
    return streamState(stream, dds::topic::kDetections, frame, now);
  }
  // The step the tracking clock would take (the numbers, or the stamps with a frame rate).
  const std::int64_t step = TrackingClock::steps(last, clock.lastStamp(), frame, message.stamp_ns(), message.frame_rate());
  if (step <= options_.max_frame_gap) return &it->second;
  error(frame_jumps_, "frame_jump", [&] {
    return std::string(dds::topic::kDetections) + " stream '" + stream + "' frame " + std::to_string(frame) + ": " +
           std::to_string(step) + (step == TrackingClock::kMaxStep ? " or more" : "") + " frames after frame " +
           std::to_string(last) + ", more than --max-frame-gap " + std::to_string(options_.max_frame_gap) +
           ": treated as a restart, the run ends and this frame starts the next (counted: frame_jumps)";
  });
  endRun(stream, message.stamp_ns(), RunEnd::Jump, frame);
  return streamState(stream, dds::topic::kDetections, frame, now);
}

void TrackerNode::expireIdleStreams(Clock::time_point now) {
  if (!options_.limits.expires() || now < next_expiry_check_) return;
  // While the join is full, detections wait unread in their queue (ingest): a stream whose
  // messages are queued is not idle. (The hold ends at most a join wait after a stream's
  // embeddings stop.)
  if (joiner_.full(now)) return;
  const auto timeout = options_.limits.idleTimeout();
  // A few looks per timeout: a stream expires within 1.25 timeouts of its last message.
  next_expiry_check_ = now + std::min<Clock::duration>(timeout / 4, kPollSlice);
  std::vector<std::pair<std::string, std::int64_t>> idle;  // name, last stamp
  for (const auto& [name, s] : streams_)
    if (now - s.last_input >= timeout) idle.emplace_back(name, s.last_stamp_ns);
  for (const auto& [name, stamp] : idle) {
    if (streams_.count(name) == 0) continue;
    ++expired_streams_;
    endRun(name, stamp, RunEnd::Idle);
  }
}

void TrackerNode::reportDdsRejections() {
  const std::uint64_t rejected = (detections_ ? detections_->rejectedByInstanceLimit() : 0) +
                                 (embeddings_ ? embeddings_->rejectedByInstanceLimit() : 0);
  if (rejected == dds_rejected_reported_) return;
  const std::uint64_t added = rejected - dds_rejected_reported_;
  dds_rejected_reported_ = rejected;
  std::uint64_t ignored = 0;  // counted by the readers: dds_rejected
  error(ignored, "dds_rejected", [&] {
    return std::to_string(added) + " input sample(s) of new streams dropped by DDS before this tracker saw them: its " +
           "input readers' instance tables are full (" + std::to_string(detections_->maxInstances()) +
           " instances each, held by writers that never unregister the streams they stopped; Fast DDS frees them when "
           "those writers unregister them or leave) (counted: dds_rejected)";
  });
}

void TrackerNode::drainEmbeddings() {
  if (lazy_) return;  // lazy re-ID takes its answers itself (awaitAnswer)
  for (std::size_t i = 0; embeddings_ && i < kQueueCapacity; ++i) {
    auto m = embeddings_->take(std::chrono::nanoseconds(0));
    if (!m) break;
    onEmbeddings(*m, Clock::now());
  }
}

void TrackerNode::endRun(const std::string& stream, std::int64_t stamp_ns, RunEnd why, std::int64_t next_frame) {
  // After --frames nothing more is tracked or published.
  if (finished() || streams_.count(stream) == 0) return;
  // Embeddings the readers queued already may be the waiting frames' (a publisher sends its
  // last frame and its end right after): join them first.
  drainEmbeddings();
  // The frame that starts the next run (a jump's, numbered above every frame of the run, or a
  // restart's, numbered back) came after its embeddings, and so may the frames after it: keep the
  // embeddings from its number on. (A restart's were dropped before, when they came ahead of the
  // old run's last frame: under load the new run's first frame then went IoU-only.)
  const bool next_run = why == RunEnd::Restart || why == RunEnd::Jump;
  std::vector<JoinedFrame> waiting =
      joiner_.endStream(stream, next_run, next_run ? next_frame : std::numeric_limits<std::int64_t>::max());
  if (!waiting.empty()) track(waiting);
  const auto it = streams_.find(stream);
  StreamState& s = it->second;
  if (s.last != nullptr) {
    if (s.refiner) {
      // The run's last frames, refined with the whole run, then its end on the refined topic.
      publishRefinedRest(stream, s);
      msg::TrackFrame end;
      end.stream(stream);
      end.run(s.run);
      end.frame(s.last_tracked);
      end.stamp_ns(stamp_ns);
      end.end_of_stream(true);
      end.config_fingerprint(config_fingerprint_);
      publish(end, *refined_);
      refined_->unregisterWhenAcknowledged(end);
    }
    publishRunEnd(stream, s, stamp_ns);
    switch (why) {
      case RunEnd::EndOfStream: ++runs_ended_end_of_stream_; break;
      case RunEnd::Restart: ++runs_ended_restart_; break;
      case RunEnd::Jump: ++runs_ended_jump_; break;
      case RunEnd::Idle: ++runs_ended_idle_; break;
    }
    // Remote solvers forget the stream too (they would start afresh on the next run's frames
    // anyway: GroupFrame.run changes).
    for (auto& [g, link] : links_) link->endStream(stream, s.run);
  }
  ended_tracks_ += s.reported.count();
  // A run that published nothing keeps its number for the next one.
  ended_runs_.ended(stream, s.last != nullptr ? s.run + 1 : s.run);
  streams_.erase(it);
}

void TrackerNode::unregisterEndedStreams() {
  tracks_->unregisterAcknowledged();
  if (refined_) refined_->unregisterAcknowledged();
  for (auto& [g, link] : links_) link->unregisterEndedStreams();
}

void TrackerNode::publishRefinedRest(const std::string& stream, StreamState& s) {
  std::vector<msg::TrackFrame> rest;
  toRefinedMessages(s, stream, s.refiner->finish(), rest);
  for (const msg::TrackFrame& m : rest) publish(m, *refined_);
}

void TrackerNode::forgetRemoteStreams() {
  // The runs do not end (no TrackFrame says so), but remote solvers outlive this process: a
  // tracker started later must not continue these tracks.
  for (const auto& [name, s] : streams_)
    if (s.last != nullptr)
      for (auto& [g, link] : links_) link->endStream(name, s.run);
}

void TrackerNode::publishRunEnd(const std::string& stream, const StreamState& s, std::int64_t stamp_ns) {
  FrameResult end;
  end.frame = s.last_tracked;
  for (const TrackReport& t : s.last->tracks) {
    if (t.state == TrackState::Deleted) continue;  // reported already, in the frame it ended
    end.tracks.push_back(t);
    end.tracks.back().state = TrackState::Deleted;
  }
  msg::TrackFrame message = dds::toTracksMessage(end, stream, stamp_ns, false, options_.config.output);
  message.run(s.run);
  message.end_of_stream(true);
  message.config_fingerprint(config_fingerprint_);
  publish(message);
  // Free the stream's instance (a writer holds a bounded number at once); a later run registers it again.
  msg::TrackFrame key;
  key.stream(stream);
  tracks_->unregisterWhenAcknowledged(key);
}

void TrackerNode::onEmbeddings(const msg::EmbeddingFrame& message, Clock::time_point now) {
  try {
    dds::validate(message);  // what needs no detections: the joiner checks the rows against the frame
  } catch (const std::invalid_argument& e) {
    error(invalid_embeddings_, std::string(e.what()) + " (stream '" + dds::printable(message.stream().c_str()) + "')");
    return;
  }
  // Dimension 0 means "no embeddings for this frame": the joiner releases it IoU-only at once.
  StreamState* state = streamState(message.stream().to_string(), dds::topic::kEmbeddings, message.frame(), now);
  if (state == nullptr) return;  // refused: counted and logged
  StreamState& s = *state;
  s.last_input = now;
  if (message.dimension() == 0) {
    joiner_.addEmbeddings(message.stream().to_string(), message.frame(), EmbeddingMatrix(0, 0), now);
    return;
  }
  if (s.embedding_dimension == 0) s.embedding_dimension = message.dimension();
  if (message.dimension() != s.embedding_dimension) {
    // Vectors of another size (another model) cannot be compared with the tracks' history.
    error(invalid_embeddings_, std::string(dds::topic::kEmbeddings) + " frame " + std::to_string(message.frame()) +
                                   ": dimension " + std::to_string(message.dimension()) + " differs from the stream's " +
                                   std::to_string(s.embedding_dimension) + " (stream '" + message.stream().to_string() + "')");
    return;
  }
  const auto rows = static_cast<Eigen::Index>(message.values().size() / message.dimension());
  EmbeddingMatrix matrix = Eigen::Map<const EmbeddingMatrix>(message.values().data(), rows,
                                                             static_cast<Eigen::Index>(message.dimension()));
  joiner_.addEmbeddings(message.stream().to_string(), message.frame(), std::move(matrix), now);
}

bool TrackerNode::ingest(Clock::time_point until) {
  const auto now = Clock::now();
  const auto wait = [&](auto slice) {
    if (until <= now) return std::chrono::nanoseconds(0);
    return std::min<std::chrono::nanoseconds>(until - now, slice);
  };
  bool any = false;
  // Block on the queue whose message we are most likely waiting for, then drain both. While the
  // joiner is full (a stream has max_pending frames waiting and its embeddings still come),
  // detections stay in their queue: taking more would only force frames out IoU-only.
  const bool joining = embeddings_ && !lazy_ && joiner_.nextDeadline() != Clock::time_point::max();
  if (joining) {
    if (auto m = embeddings_->take(wait(kJoinSlice))) {
      onEmbeddings(*m, Clock::now());
      any = true;
    }
  } else if (auto m = detections_->take(wait(kPollSlice))) {
    onDetections(*m, Clock::now());
    any = true;
  }
  for (int i = 0; i < kDrainBatch && !joiner_.full(Clock::now()); ++i) {
    auto m = detections_->take(std::chrono::nanoseconds(0));
    if (!m) break;
    onDetections(*m, Clock::now());
    any = true;
  }
  for (int i = 0; embeddings_ && !lazy_ && i < kDrainBatch; ++i) {
    auto m = embeddings_->take(std::chrono::nanoseconds(0));
    if (!m) break;
    onEmbeddings(*m, Clock::now());
    any = true;
  }
  return any;
}

std::unique_ptr<Tracker> TrackerNode::makeTracker(const std::string& stream, std::uint32_t run) {
  auto tracker = std::make_unique<Tracker>(options_.config, pool_);
  Tracker* t = tracker.get();
  const Recovery recovery = options_.state_recovery ? Recovery::On : Recovery::Off;
  for (auto& [g, link] : links_) {
    const std::size_t group = g;
    tracker->replaceGroupSolver(
        g, std::make_unique<FailoverSolver>(std::make_unique<DdsGroupSolver>(*link, stream, run, options_.solver_timeout),
                                            [t, group] { return t->makeLocalSolver(group); },
                                            std::make_unique<FailoverLog>(*remote_stats_, link->group(), stream, recovery),
                                            recovery));
  }
  // Pipelining pays only where a group waits for a remote answer; lazy re-ID steps one frame at
  // a time (a remote group cannot split its step).
  if (!links_.empty() && !lazy_) tracker->setMaxInFlight(options_.pipeline_depth);
  return tracker;
}

void TrackerNode::fill(FrameJob& job, const FrameResult& result) {
  const JoinedFrame& joined = *job.joined;
  job.step_us = result.total_us;
  // Per-stream state only: this stream's task is the only one touching it.
  job.stream->reported.add(result.tracks, options_.config.output);
  job.message = dds::toTracksMessage(result, joined.stream, job.stamp_ns, joined.iou_only, options_.config.output);
  job.message.config_fingerprint(config_fingerprint_);
  // The Tracker counted on the tracking clock; subscribers see the DetectionFrame's number.
  job.message.frame(job.number);
  job.message.run(job.stream->run);
  job.stream->last = &result;
  job.stream->last_tracked = job.number;
  job.refined.clear();
  if (StreamState& s = *job.stream; s.refiner) {
    s.lagged.push_back({job.number, job.stamp_ns});
    toRefinedMessages(s, joined.stream, s.refiner->add(result), job.refined);
  }
}

void TrackerNode::toRefinedMessages(StreamState& s, const std::string& stream,
                                    std::vector<OfflineTrackBuffer::FrameRows> rows,
                                    std::vector<msg::TrackFrame>& out) const {
  for (auto& [clock, tracks] : rows) {
    // The refiner gives each frame it was given once, in order: this one is the oldest lagged.
    const StreamState::Lagged at = s.lagged.front();
    s.lagged.pop_front();
    FrameResult refined;
    refined.frame = clock;
    refined.tracks = std::move(tracks);
    msg::TrackFrame& m = out.emplace_back(dds::toTracksMessage(refined, stream, at.stamp_ns, false, options_.config.output));
    // Every refined row is an output row (backfilled tentative and interpolated ones too).
    for (msg::Track& t : m.tracks()) t.reported(true);
    m.frame(at.number);
    m.run(s.run);
    m.config_fingerprint(config_fingerprint_);
  }
}

void TrackerNode::refuse(FrameJob& job, const std::invalid_argument& e) {
  // The Tracker validates before it changes any state, so the stream continues unharmed.
  const JoinedFrame& joined = *job.joined;
  job.error = std::string(dds::topic::kDetections) + " stream '" + joined.stream + "': " + e.what();
  if (joined.frame.number != job.number)
    job.error += " (frame " + std::to_string(joined.frame.number) + " on the stream's tracking clock is frame " +
                 std::to_string(job.number) + ")";
}

void TrackerNode::solve(FrameJob& job) {
  try {
    fill(job, job.stream->tracker->step(job.joined->frame));
  } catch (const std::invalid_argument& e) {
    refuse(job, e);
  }
}

void TrackerNode::solvePipelined(std::size_t first, std::size_t last) {
  Tracker& tracker = *jobs_[order_[first]].stream->tracker;
  // The jobs in flight are a contiguous range of order_ (refused frames are skipped over).
  std::size_t oldest = first, peak = 0;
  const auto collectOne = [&] {
    while (!jobs_[order_[oldest]].error.empty()) ++oldest;
    fill(jobs_[order_[oldest]], tracker.collect());
    ++oldest;
  };
  for (std::size_t k = first; k < last; ++k) {
    FrameJob& job = jobs_[order_[k]];
    try {
      // False: the depth is reached, or the frame's limits need the exact track counts. Then
      // collect down to half the depth: the frames submitted next queue up and go to the remote
      // solvers as one batch at the next collect() (GroupSolver::flush), which they solve while
      // the previous batch's answers are merged here. Collecting one frame at a time would send
      // one frame per batch.
      while (!tracker.submit(job.joined->frame)) {
        const std::size_t keep = tracker.inFlight() / 2;
        do collectOne();
        while (tracker.inFlight() > keep);
      }
      peak = std::max(peak, tracker.inFlight());
    } catch (const std::invalid_argument& e) {
      refuse(job, e);
    }
  }
  while (tracker.inFlight() > 0) collectOne();
  if (remote_stats_) RemoteStats::raise(remote_stats_->pipeline_peak, peak);
}

void TrackerNode::askForEmbeddings(FrameJob& job) {
  Frame& frame = job.joined->frame;
  frame.embeddings.resize(0, 0);
  frame.embedded.clear();
  const std::vector<int>* rows = nullptr;
  try {
    rows = &job.stream->tracker->prepare(frame, embeddingNeed(job.number, options_.config.reid.refresh_period));
  } catch (const std::invalid_argument&) {
    return;  // refused, nothing changed: solve()'s step() refuses it again and reports it
  }
  ++reid_frames_;
  if (rows->empty()) return;  // stage 1 took every detection: no re-ID at all for this frame
  const std::string& stream = job.joined->stream;
  const auto start = Clock::now();
  ++reid_requests_;
  reid_requested_ += rows->size();
  std::optional<msg::EmbeddingFrame> answer;
  if (requests_->write(dds::toEmbeddingRequest(stream, job.number, *rows)))
    answer = awaitAnswer(stream, job.number, start + options_.reid_wait);
  reid_wait_us_.add(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  if (!answer) {
    ++reid_timeouts_;
    job.joined->iou_only = true;  // the TrackFrame says stage 2 had no embeddings
    return;
  }
  // Usable only when it lists asked-for rows, in a dimension the stream keeps: other rows would
  // refresh the history of tracks stage 1 matched, and then differ from cort-track. Fewer rows
  // are fine (cort-reid's limits.max_per_class): those detections go without embeddings.
  const auto& index = answer->detection_index();
  const bool same_rows = !index.empty() && std::includes(rows->begin(), rows->end(), index.begin(), index.end());
  std::uint32_t& dimension = job.stream->embedding_dimension;
  if (answer->dimension() > 0 && dimension == 0) dimension = answer->dimension();
  if (!same_rows || answer->dimension() == 0 || answer->dimension() != dimension) {
    ++reid_mismatched_;
    errors_.print("reid_mismatched", [&] {
      return std::string(dds::topic::kEmbeddings) + " frame " + std::to_string(job.number) + " (stream '" +
             dds::printable(stream) + "'): the answer holds " + std::to_string(index.size()) + " rows of dimension " +
             std::to_string(answer->dimension()) + " for " + std::to_string(rows->size()) +
             " asked-for detections; stepped without embeddings (counted: reid_mismatched)";
    });
    job.joined->iou_only = true;
    return;
  }
  const auto dim = static_cast<Eigen::Index>(dimension);
  frame.embeddings = EmbeddingMatrix::Zero(static_cast<Eigen::Index>(frame.detections.size()), dim);
  frame.embedded.assign(frame.detections.size(), 0);
  for (std::size_t k = 0; k < index.size(); ++k) {
    frame.embeddings.row(index[k]) =
        Eigen::Map<const Eigen::Matrix<float, 1, Eigen::Dynamic>>(answer->values().data() + k * static_cast<std::size_t>(dim), dim);
    frame.embedded[static_cast<std::size_t>(index[k])] = 1;
  }
}

std::optional<msg::EmbeddingFrame> TrackerNode::awaitAnswer(const std::string& stream, std::int64_t frame,
                                                            Clock::time_point deadline) {
  // One request is outstanding at a time, so any other answer is one that came too late.
  for (;;) {
    const auto now = Clock::now();
    if (now >= deadline || stopping()) return std::nullopt;
    auto m = embeddings_->take(std::min<Clock::duration>(deadline - now, kPollSlice));
    if (!m) continue;
    try {
      dds::validate(*m);
    } catch (const std::invalid_argument& e) {
      error(invalid_embeddings_, std::string(e.what()) + " (stream '" + dds::printable(m->stream().c_str()) + "')");
      continue;
    }
    if (m->frame() == frame && m->stream() == stream) return m;
    ++reid_stale_answers_;
  }
}

void TrackerNode::publish(const msg::TrackFrame& message) { publish(message, *tracks_); }

void TrackerNode::publish(const msg::TrackFrame& message, TracksWriter& writer) {
  // A KEEP_ALL writer's write() gives up after the reliability max_blocking_time (100 ms) while a
  // reader is a whole history behind; --lossless means waiting as long as it takes.
  bool written = writer.write(message);
  while (!written && options_.lossless && !stopping() && writer.matchedReaders() > 0) written = writer.write(message);
  if (!written)
    error(publish_failures_, "publish_failure", [&] {
      return writer.topicName() + " frame " + std::to_string(message.frame()) + " not published: " +
             writer.describeFailure(message, message.stream().to_string()) + " (counted: publish_failures)";
    });
}

void TrackerNode::solveInParallel(std::size_t begin, std::size_t end) {
  // One task per stream, its frames in release order: a stream's Tracker is never stepped by two
  // threads, and which stream runs where changes nothing.
  order_.resize(end - begin);
  for (std::size_t i = begin; i < end; ++i) order_[i - begin] = i;
  std::stable_sort(order_.begin(), order_.end(), [this](std::size_t a, std::size_t b) {
    return std::less<const StreamState*>()(jobs_[a].stream, jobs_[b].stream);
  });
  runs_.clear();
  for (std::size_t k = 0; k < order_.size(); ++k) {
    if (runs_.empty() || jobs_[order_[k]].stream != jobs_[order_[runs_.back().first]].stream)
      runs_.emplace_back(k, k);
    runs_.back().second = k + 1;
  }
  pool_.run(static_cast<int>(runs_.size()), [this](int task) {
    const auto [first, last] = runs_[static_cast<std::size_t>(task)];
    if (jobs_[order_[first]].stream->tracker->maxInFlight() > 1) {
      solvePipelined(first, last);
      return;
    }
    if (remote_stats_) RemoteStats::raise(remote_stats_->pipeline_peak, 1);  // one frame at a time
    for (std::size_t k = first; k < last; ++k) solve(jobs_[order_[k]]);
  });
}

void TrackerNode::track(std::vector<JoinedFrame>& released) {
  // Serial: the stream states (a map), their Trackers and stamps.
  jobs_.resize(released.size());
  for (std::size_t i = 0; i < released.size(); ++i) {
    FrameJob& job = jobs_[i];
    job.joined = &released[i];
    job.stream = &streams_[released[i].stream];
    job.error.clear();
  }
  std::size_t begin = 0;
  while (begin < jobs_.size() && !finished()) {
    // No more than max_frames are tracked; a rejected frame does not count, so go round again.
    std::size_t end = jobs_.size();
    if (options_.max_frames > 0) end = std::min<std::size_t>(end, begin + (options_.max_frames - frames_));
    for (std::size_t i = begin; i < end; ++i) {
      FrameJob& job = jobs_[i];
      StreamState& s = *job.stream;
      if (!s.tracker) {
        s.tracker = makeTracker(job.joined->stream, s.run);
        if (options_.fixed_lag)
          s.refiner = std::make_unique<FixedLagRefiner>(options_.config.offline, options_.config.output, *options_.fixed_lag);
        ++runs_started_;
        if (s.run == 0) ++streams_started_;
      }
      job.stamp_ns = 0;
      job.number = job.joined->frame.number;
      if (!s.stamps.empty()) {
        // The joiner releases a stream's frames in arrival order, so the front is this frame.
        job.stamp_ns = s.stamps.front().stamp_ns;
        job.joined->frame.number = s.stamps.front().clock;  // what the Tracker steps (tracking_clock.hpp)
        s.stamps.pop_front();
      }
    }
    if (lazy_) {
      // Lazy re-ID: one frame at a time, each blocking at most reid_wait for its embeddings.
      for (std::size_t i = begin; i < end; ++i) {
        askForEmbeddings(jobs_[i]);
        solve(jobs_[i]);
      }
    } else {
      solveInParallel(begin, end);
    }
    for (std::size_t i = begin; i < end; ++i) {
      const FrameJob& job = jobs_[i];
      if (!job.error.empty()) {
        error(invalid_frames_, job.error);
        continue;
      }
      step_us_.add(job.step_us);
      health_->addLatency(job.step_us);
      publish(job.message);
      for (const msg::TrackFrame& m : job.refined) publish(m, *refined_);
      ++frames_;
    }
    begin = end;
  }
}

void TrackerNode::startUp() {
  // Remote groups: wait (bounded) for each group's solver before subscribing. A group whose
  // solver never came fails over on its first frame.
  const auto solvers_deadline = Clock::now() + options_.wait_solvers;
  std::string matched, missing;  // remote groups, for the readiness status
  for (auto& [g, link] : links_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(solvers_deadline - Clock::now());
    if (link->waitForSolver(std::max(left, std::chrono::milliseconds(0)))) {
      matched += (matched.empty() ? "" : ",") + link->group();
    } else {
      missing += (missing.empty() ? "" : ",") + link->group();
      log_ << "cort-tracker: warning: no cort-solver for group " << link->group() << " within "
           << options_.wait_solvers.count() << " ms; its frames are solved locally until one appears\n";
    }
  }
  // Lazy re-ID: a request written before cort-reid's reader matched would be lost (VOLATILE), so
  // the input waits (bounded, as for the tracks subscribers) for one.
  if (lazy_) {
    const auto deadline = Clock::now() + options_.wait_subscribers_timeout;
    while (!stopping() && !requests_->waitForReaders(1, std::chrono::milliseconds(50))) {
      health_->poll([this] { return healthFigures(); }, msg::HEALTH_STARTING);
      if (Clock::now() >= deadline) {
        log_ << "cort-tracker: warning: no " << dds::topic::kEmbeddingRequests << " subscriber (cort-reid --mode lazy) after "
             << options_.wait_subscribers_timeout.count() << " ms; starting anyway (frames without an answer wait "
             << std::chrono::duration_cast<std::chrono::milliseconds>(options_.reid_wait).count() << " ms each)\n";
        break;
      }
    }
  }
  if (options_.wait_subscribers > 0) {
    const auto deadline = Clock::now() + options_.wait_subscribers_timeout;
    // With --fixed-lag a subscriber of cort/tracks/refined counts as well (a recorder of it).
    const auto subscribers = [this] { return tracks_->matchedReaders() + (refined_ ? refined_->matchedReaders() : 0); };
    while (!stopping() && subscribers() < options_.wait_subscribers) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      health_->poll([this] { return healthFigures(); }, msg::HEALTH_STARTING);
      if (Clock::now() >= deadline) {
        log_ << "cort-tracker: warning: fewer than " << options_.wait_subscribers << " " << dds::topic::kTracks
             << (refined_ ? std::string(" or ") + dds::topic::kRefinedTracks : std::string())
             << " subscriber(s) after " << options_.wait_subscribers_timeout.count() << " ms; starting anyway\n";
        break;
      }
    }
  }
  // The input last: a replay waiting for its subscribers starts only once everything above is up.
  const auto streams = static_cast<std::int32_t>(options_.limits.max_streams);
  detections_ = std::make_unique<DetectionsReader>(participant_, dds::topic::kDetections,
                                                   dds::detectionsQos(options_.reliability).withMaxStreams(streams),
                                                   kQueueCapacity);
  detections_->setWaitMode(options_.wait_mode);
  if (options_.expect_embeddings) {
    embeddings_ = std::make_unique<EmbeddingsReader>(participant_, dds::topic::kEmbeddings,
                                                     dds::embeddingsQos(options_.reliability).withMaxStreams(streams),
                                                     kQueueCapacity);
    embeddings_->setWaitMode(options_.wait_mode);
  }
  if (options_.on_ready && !stopping()) {
    std::string status = "tracking on domain " + std::to_string(participant_.domainId());
    if (!matched.empty()) status += "; remote groups " + matched + " matched";
    if (!missing.empty()) status += "; no solver for " + missing + " (solved here until one appears)";
    options_.on_ready(status);
  }
}

bool TrackerNode::stopping() const { return stop_ || dds::shutdownRequested(); }

void TrackerNode::run(std::chrono::milliseconds ack_timeout) {
  startUp();
  auto last_input = Clock::now();
  bool had_input = false;
  const auto idle = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.idle_timeout_s));
  while (!stopping() && !finished()) {
    auto until = joiner_.nextDeadline();
    if (until == Clock::time_point::max()) until = Clock::now() + kPollSlice;
    // Holding the input back (a full join) is not idleness: the detections are there, unread.
    if (ingest(until) || joiner_.full(Clock::now())) {
      had_input = true;
      last_input = Clock::now();
    }
    std::vector<JoinedFrame> released = joiner_.release(Clock::now());
    if (!released.empty()) track(released);
    expireIdleStreams(Clock::now());
    reportDdsRejections();
    unregisterEndedStreams();
    health_->poll([this] { return healthFigures(); });
    if (options_.idle_timeout_s > 0 && had_input && Clock::now() - last_input > idle) break;
  }
  if (options_.on_stopping) options_.on_stopping("stopping after " + std::to_string(frames_) + " frames");
  // The runs do not end at a stop, but the frames each refiner still holds go out, refined with
  // what the run gave so far (publishRefinedRest).
  for (auto& [stream, s] : streams_)
    if (s.refiner && s.last != nullptr) publishRefinedRest(stream, s);
  health_->stop(healthFigures());
  forgetRemoteStreams();
  if (tracks_->matchedReaders() > 0 && !tracks_->waitForAcknowledgments(ack_timeout))
    log_ << "cort-tracker: warning: not every " << dds::topic::kTracks << " reader acknowledged within "
         << ack_timeout.count() << " ms\n";
  if (refined_ && refined_->matchedReaders() > 0 && !refined_->waitForAcknowledgments(ack_timeout))
    log_ << "cort-tracker: warning: not every " << dds::topic::kRefinedTracks << " reader acknowledged within "
         << ack_timeout.count() << " ms\n";
  // A recorder names classes from the configuration: it must have it before this writer goes
  // (TRANSIENT_LOCAL only helps while the tracker runs).
  if (config_writer_->matchedReaders() > 0 && !config_writer_->waitForAcknowledgments(ack_timeout))
    log_ << "cort-tracker: warning: not every " << dds::topic::kTrackerConfig << " reader acknowledged within "
         << ack_timeout.count() << " ms\n";
}

dds::HealthFigures TrackerNode::healthFigures() const {
  dds::HealthFigures f;
  f.frames = frames_;
  f.dropped = (detections_ ? detections_->dropped() : 0) + (embeddings_ ? embeddings_->dropped() : 0);
  f.lost = (detections_ ? detections_->lost() : 0) + (embeddings_ ? embeddings_->lost() : 0);
  f.invalid = invalid_frames_ + invalid_embeddings_ + refused_frames_ + (detections_ ? detections_->refused() : 0) +
              (embeddings_ ? embeddings_->refused() : 0);
  return f;
}

TrackerNodeSummary TrackerNode::summary() const {
  TrackerNodeSummary s;
  s.config_fingerprint = config_fingerprint_;
  s.frames = frames_;
  s.streams = streams_started_;
  s.runs = runs_started_;
  s.runs_ended_end_of_stream = runs_ended_end_of_stream_;
  s.runs_ended_restart = runs_ended_restart_;
  s.runs_ended_jump = runs_ended_jump_;
  s.runs_ended_idle = runs_ended_idle_;
  s.expired_streams = expired_streams_;
  s.max_streams = options_.limits.max_streams;
  s.streams_open = streams_.size();
  s.streams_peak = streams_peak_;
  s.refused_frames = refused_frames_;
  s.refused_streams = refused_streams_;
  s.dds_rejected = (detections_ ? detections_->rejectedByInstanceLimit() : 0) +
                   (embeddings_ ? embeddings_->rejectedByInstanceLimit() : 0);
  s.duplicate_frames = duplicate_frames_;
  s.frame_jumps = frame_jumps_;
  s.log_lines_held_back = errors_.heldBack();
  s.tracks = ended_tracks_;
  for (const auto& [name, stream] : streams_) s.tracks += stream.reported.count();
  const JoinStats& j = joiner_.stats();
  s.iou_only_late = j.late;
  s.iou_only_overflow = j.overflow;
  s.iou_only_skipped = j.skipped;
  s.iou_only_run_end = j.run_end;
  s.stale_embeddings = j.stale_embeddings;
  s.mismatched_embeddings = j.mismatched_embeddings;
  s.invalid_frames = invalid_frames_;
  s.class_table_mismatches = class_table_mismatches_;
  s.invalid_embeddings = invalid_embeddings_;
  s.dropped = (detections_ ? detections_->dropped() : 0) + (embeddings_ ? embeddings_->dropped() : 0);
  s.lost = (detections_ ? detections_->lost() : 0) + (embeddings_ ? embeddings_->lost() : 0);
  s.refused_samples = (detections_ ? detections_->refused() : 0) + (embeddings_ ? embeddings_->refused() : 0) +
                      (monitor_ ? monitor_->refused() : 0);
  for (const auto& [g, link] : links_) s.refused_samples += link ? link->refused() : 0;
  s.invalid_statuses = monitor_ ? monitor_->invalid() : 0;
  s.publish_failures = publish_failures_;
  s.step_mean_us = step_us_.mean();
  s.step_p99_us = step_us_.percentile(99.0);
  s.step_p50_us = step_us_.percentile(50.0);
  s.lazy_reid = lazy_;
  s.reid_frames = reid_frames_;
  s.reid_requests = reid_requests_;
  s.reid_requested = reid_requested_;
  s.reid_timeouts = reid_timeouts_;
  s.reid_mismatched = reid_mismatched_;
  s.reid_stale_answers = reid_stale_answers_;
  s.reid_wait_p50_us = reid_wait_us_.percentile(50.0);
  s.reid_wait_p99_us = reid_wait_us_.percentile(99.0);
  s.step_max_us = step_us_.max();
  if (remote_stats_) {
    s.failovers = remote_stats_->failovers.load();
    s.handbacks = remote_stats_->handbacks.load();
    s.remote_frames = remote_stats_->remote_frames.load();
    s.state_recoveries = remote_stats_->state_recoveries.load();
    s.state_losses = remote_stats_->state_losses.load();
    s.pipeline_peak = remote_stats_->pipeline_peak.load();
    s.failover_in_flight = remote_stats_->failover_in_flight.load();
  }
  for (const auto& [g, link] : links_) {
    s.refused_answers += link ? link->refusedAnswers() : 0;
    s.refused_states += link ? link->refusedStates() : 0;
  }
  return s;
}

}  // namespace cort::service
