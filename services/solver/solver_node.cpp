#include "solver_node.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/group_state.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::service {

namespace {

// The group named `name` of the configuration; checked before any DDS entity exists.
ClassGroup findGroup(const TrackerConfig& config, const std::string& name) {
  const ClassNames classes(config.classes);
  try {
    return findClassGroup(makeClassGroups(config, classes), classes, name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--group: ") + e.what());
  }
}

// At full speed a stream's frames come thousands a second: a state every state_period frames
// would be one more sample per batch and cost about 9 % of the remote pipeline's throughput
// (tools/bench-pipeline.sh --only remote). At most one per stream this often (at 8,000 frames/s,
// one per 80 frames, well within the tracker's FailoverSolver::kMaxReplayFrames); at a camera's
// pace it changes nothing.
constexpr auto kMinStateInterval = std::chrono::milliseconds(10);

std::string seconds(std::chrono::milliseconds ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", static_cast<double>(ms.count()) / 1000.0);
  return text;
}

}  // namespace

SolverNode::Configuration SolverNode::makeConfiguration(const config::CortConfig& config, const std::string& group) {
  Configuration c;
  c.tracker = config.tracker;
  applyMode(c.tracker, config.mode);
  validate(c.tracker);
  c.fingerprint = config::configFingerprint(config);
  c.yaml = config::toYaml(config);
  c.group = findGroup(c.tracker, group);
  return c;
}

SolverNode::SolverNode(SolverNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log ? *options_.log : std::cerr),
      configuration_(options_.config ? std::optional<Configuration>(makeConfiguration(*options_.config, options_.group))
                                     : std::nullopt),
      participant_("cort-solver", options_.domain, options_.security),
      warnings_(log_, "cort-solver: ") {
  dds::checkProcessKey(dds::processId() + ":" + options_.group, "solver_id");  // not truncated by the bounded key
  status_.solver_id(dds::processId() + ":" + options_.group);
  status_.group(options_.group);
  status_.host(dds::hostName());
  status_.frames_solved(0);
  summary_.group = options_.group;
  summary_.solver_id = status_.solver_id().to_string();
  summary_.domain = participant_.domainId();
  // Always read the trackers' configurations: to adopt one, or to say loudly which differ.
  configs_ = std::make_unique<ConfigReader>(participant_, dds::topic::kTrackerConfig, dds::trackerConfigQos(), 64);
  health_ = std::make_unique<dds::HealthPublisher>(participant_, "cort-solver", options_.health_period_s);
  if (configuration_) {
    summary_.config_source = "own";
    startServing();
  }
}

SolverNode::~SolverNode() = default;

void SolverNode::startServing() {
  const ClassGroup& group = configuration_->group;
  status_.config_fingerprint(configuration_->fingerprint);
  summary_.config_fingerprint = config::formatFingerprint(configuration_->fingerprint);
  // Twice the streams: ended ones wait there for the tracker's acknowledgments.
  const auto streams = static_cast<std::int32_t>(options_.limits.max_streams);
  tracks_ = std::make_unique<TracksWriter>(participant_, dds::topic::groupTracks(group.name),
                                           dds::groupQos().withMaxStreams(2 * streams));
  status_writer_ = std::make_unique<StatusWriter>(participant_, dds::topic::kSolverStatus, dds::solverStatusQos());
  if (options_.state_period > 0)
    states_ = std::make_unique<StateWriter>(participant_, dds::topic::groupState(group.name),
                                            dds::groupStateQos().withMaxStreams(2 * streams));
  frames_ = std::make_unique<FramesReader>(participant_, dds::topic::groupFrames(group.name),
                                           dds::groupQos().withMaxStreams(streams), 1024);
  if (options_.busy_poll) frames_->setWaitMode(dds::WaitMode::Spin);
  // active=false until this solver is matched both ways (a tracker's group-frames writer and
  // group-tracks reader): a tracker hands a group back to a solver only once it is active.
  announce(false);
}

bool SolverNode::adopt() {
  const auto start = std::chrono::steady_clock::now();
  const bool bounded = options_.wait_config.count() > 0;
  if (options_.progress) {
    log_ << "cort-solver: waiting for a cort-tracker's configuration on " << dds::topic::kTrackerConfig << " (domain "
         << summary_.domain << ", group " << options_.group << ", "
         << (bounded ? "up to " + seconds(options_.wait_config) + " s" : std::string("no time limit"))
         << "; Ctrl-C stops)\n";
    log_.flush();
  }
  while (!stopping()) {
    if (bounded && std::chrono::steady_clock::now() - start >= options_.wait_config)
      throw std::runtime_error("no cort-tracker published its configuration on " +
                               std::string(dds::topic::kTrackerConfig) + " within " + seconds(options_.wait_config) +
                               " s (domain " + std::to_string(summary_.domain) +
                               "): start cort-tracker, or give cort-solver its configuration with -c");
    health_->poll([this] { return healthFigures(); }, msg::HEALTH_STARTING);
    auto message = configs_->take(std::chrono::milliseconds(100));
    if (!message) continue;
    dds::AdoptedConfiguration adopted;
    try {
      adopted = dds::fromConfigurationMessage(*message);
    } catch (const std::invalid_argument& e) {
      log_ << "cort-solver: error: " << e.what() << "; not adopted\n";
      continue;
    }
    // A tracker's configuration without this group: an error naming the groups it has.
    configuration_ = makeConfiguration(adopted.config, options_.group);
    summary_.config_source = "adopted from cort-tracker " + adopted.tracker_id;
    if (options_.progress)
      log_ << "cort-solver: adopted configuration " << config::formatFingerprint(adopted.fingerprint)
           << " of cort-tracker " << adopted.tracker_id << "\n";
    startServing();
    return true;
  }
  return false;
}

void SolverNode::check(const msg::TrackerConfiguration& message) {
  if (message.fingerprint() == configuration_->fingerprint) return;
  if (!refused_configs_.insert(message.fingerprint()).second) return;
  ++summary_.refused_configurations;
  const dds::ConfigDifference d = dds::firstDifference(message.yaml(), configuration_->yaml);
  log_ << "cort-solver: error: cort-tracker " << message.tracker() << " runs configuration "
       << config::formatFingerprint(message.fingerprint()) << ", this solver "
       << config::formatFingerprint(configuration_->fingerprint)
       << (d.key.empty() ? std::string() : " (first difference: " + d.describe("tracker", "solver") + ")")
       << "; its frames are refused: start cort-solver without -c/--set/-g/-m to adopt the tracker's configuration\n";
  log_.flush();
}

bool SolverNode::accepts(const msg::GroupFrame& message) {
  if (message.config_fingerprint() == configuration_->fingerprint) return true;
  summary_.refused_frames += message.frames().size();
  if (refused_frames_.insert(message.config_fingerprint()).second) {
    log_ << "cort-solver: error: " << dds::topic::groupFrames(configuration_->group.name) << " stream '"
         << message.stream() << "': made with configuration "
         << config::formatFingerprint(message.config_fingerprint()) << ", this solver runs "
         << config::formatFingerprint(configuration_->fingerprint)
         << "; refused, with every frame of that configuration (counted as refused_frames)\n";
    log_.flush();
  }
  return false;
}

bool SolverNode::stopping() const { return stop_ || dds::shutdownRequested(); }

void SolverNode::announce(bool active) {
  status_.active(active);
  if (!status_writer_->write(status_))
    log_ << "cort-solver: warning: cannot publish " << dds::topic::kSolverStatus << "\n";
}

void SolverNode::run() {
  if (!configuration_ && !adopt()) return;
  if (options_.progress)
    log_ << "cort-solver: domain " << summary_.domain
         << (participant_.securityProfile().empty() ? "" : " (secured: " + participant_.securityProfile() + ")") << ", group " << configuration_->group.name << ", solver_id "
         << summary_.solver_id << ", configuration " << summary_.config_fingerprint << "\n";
  if (options_.on_ready && !stopping())
    options_.on_ready("serving group " + configuration_->group.name + " on domain " + std::to_string(summary_.domain) +
                      ", configuration " + summary_.config_fingerprint);
  bool active = false;
  while (!stopping()) {
    while (auto config = configs_->take(std::chrono::nanoseconds(0))) check(*config);
    if (!active && frames_->matchedWriters() > 0 && tracks_->matchedReaders() > 0) {
      active = true;
      summary_.activated = true;
      announce(true);
      if (options_.progress) log_ << "cort-solver: a tracker is matched both ways; active\n";
    }
    auto received = frames_->takeReceived(std::chrono::milliseconds(active ? 100 : 10));
    if (received) solve(received->sample, received->writer);
    expireIdleStreams(std::chrono::steady_clock::now());
    tracks_->unregisterAcknowledged();  // the ended streams' instances (forget)
    if (states_) states_->unregisterAcknowledged();
    health_->poll([this] { return healthFigures(); });
  }
  if (options_.on_stopping) options_.on_stopping("stopping after " + std::to_string(summary_.solved) + " frames");
  health_->stop(healthFigures());
  if (tracks_->matchedReaders() > 0) tracks_->waitForAcknowledgments(std::chrono::seconds(2));
  summary_.streams = solvers_.size();
  summary_.log_lines_held_back = warnings_.heldBack();
}

dds::HealthFigures SolverNode::healthFigures() const {
  dds::HealthFigures f;
  f.frames = summary_.solved;
  f.dropped = frames_ ? frames_->dropped() : 0;
  f.lost = frames_ ? frames_->lost() : 0;
  f.invalid = summary_.invalid + summary_.refused_frames + summary_.refused_streams + summary_.refused_expired +
              (frames_ ? frames_->refused() : 0);
  return f;
}

void SolverNode::solve(const msg::GroupFrame& message, const dds::WriterId& tracker) {
  if (!accepts(message)) return;
  const ClassGroup& group = configuration_->group;
  try {
    if (message.group() != group.name)
      throw std::invalid_argument(dds::topic::groupFrames(group.name) + ": group is '" +
                                  dds::printable(message.group()) + "'");
    dds::validate(message);  // the batch as a whole: one invalid frame refuses it all
  } catch (const std::invalid_argument& e) {
    ++summary_.refused_batches;
    summary_.invalid += std::max<std::size_t>(message.frames().size(), 1);
    warnings_.print("invalid", [&] { return std::string("refused batch: ") + e.what(); });
    return;
  }
  if (message.end_of_stream()) {
    endStream(message, tracker);
    return;
  }
  if (message.frames().empty()) return;  // nothing to solve, nothing to answer
  ClassSolver* found = solverOf(message, tracker);
  if (found == nullptr) return;  // refused: counted, logged
  ClassSolver& solver = *found;
  const std::string stream = message.stream().to_string();
  StreamSolver& held = solvers_.at(stream);
  if (!message.resume().empty()) {
    // A hand-back: the tracker's tracks replace whatever this solver had of the run.
    try {
      solver.restore(dds::toGroupSnapshot(message.resume().front()));
    } catch (const std::invalid_argument& e) {
      ++summary_.refused_resumes;
      ++summary_.refused_batches;
      summary_.invalid += message.frames().size();
      warnings_.print("resume", [&] {
        return "refused batch: " + dds::topic::groupFrames(group.name) + " stream '" + stream +
               "': its resume state does not suit the group: " + e.what();
      });
      return;
    }
    ++summary_.resumed;
    held.since_state = 0;
  }
  msg::GroupTracks answer;
  answer.stream(message.stream());
  answer.run(message.run());
  answer.group(group.name);
  std::size_t answer_tracks = 0;
  const auto publish = [&] {
    if (answer.frames().empty()) return;
    if (!tracks_->write(answer)) {
      ++summary_.publish_failures;
      log_ << "cort-solver: warning: cannot publish tracks of frames " << answer.frames().front().frame() << ".."
           << answer.frames().back().frame() << "\n";
    }
    answer.frames().clear();
    answer_tracks = 0;
  };
  for (const msg::GroupFrameEntry& entry : message.frames()) {
    const Frame frame = dds::toGroupFrame(entry, &index_);
    local_.resize(frame.detections.size());
    std::iota(local_.begin(), local_.end(), 0);
    const std::vector<TrackReport>* step = nullptr;
    try {
      const auto started = std::chrono::steady_clock::now();
      step = &solver.step(frame, local_);
      health_->addLatency(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count());
    } catch (const FrameRefused& e) {
      // Refused before the solver changed: its stream goes on with the next frame (the tracker
      // gets no answer for this one and fails over).
      if (++summary_.invalid <= 100)
        log_ << "cort-solver: skipped: " << dds::topic::groupFrames(group.name) << " stream '" << stream
             << "' frame " << entry.frame() << ": " << e.what() << "\n";
      continue;
    }
    const std::vector<TrackReport>& solved = *step;
    reports_.assign(solved.begin(), solved.end());  // remapped below; the solver keeps its own
    for (TrackReport& r : reports_)
      if (r.detection_index >= 0) r.detection_index = index_[static_cast<std::size_t>(r.detection_index)];
    // One answer per batch, unless its tracks would exceed what a tracker accepts in one sample.
    if (answer_tracks + reports_.size() > dds::kMaxTracks) publish();
    answer.frames().push_back(dds::toGroupTracksEntry(reports_, solver.timings(), entry.frame()));
    answer_tracks += reports_.size();
    ++summary_.solved;
  }
  ++summary_.batches;
  publish();
  held.since_state += static_cast<std::uint32_t>(message.frames().size());
  if (!states_ || held.since_state < options_.state_period) return;
  const auto now = std::chrono::steady_clock::now();  // (read only when a state is due)
  if (now - held.last_state >= kMinStateInterval) {
    // After the answer, so that it costs the tracker's wait nothing.
    held.since_state = 0;
    held.last_state = now;
    if (states_->write(dds::toGroupStateMessage(solver.snapshot(), stream, message.run(), group.name,
                                                configuration_->fingerprint)))
      ++summary_.states_published;
    else
      ++summary_.publish_failures;
  }
}

namespace {
// A run of a stream from one tracker (its group-frames writer): "<stream>\n<run>\n<writer hex>".
std::string runKey(const std::string& stream, std::uint32_t run, const dds::WriterId& tracker) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string key = stream + "\n" + std::to_string(run) + "\n";
  const eprosima::fastrtps::rtps::octet* bytes = tracker.value;
  for (std::size_t i = 0; i < 16; ++i) {  // the handle's 16 bytes (a GUID)
    key += kHex[(bytes[i] >> 4) & 0xF];
    key += kHex[bytes[i] & 0xF];
  }
  return key;
}
}  // namespace

ClassSolver* SolverNode::solverOf(const msg::GroupFrame& message, const dds::WriterId& tracker) {
  const std::string stream = message.stream().to_string();
  const auto where = [&] {  // built only for a line that is printed
    return dds::topic::groupFrames(configuration_->group.name) + " stream '" + stream + "' run " +
           std::to_string(message.run()) + " frame " + std::to_string(message.frames().front().frame());
  };
  auto it = solvers_.find(stream);
  if (it == solvers_.end()) {
    // A fresh solver for the middle of a run would not have the run's tracks: refuse, and the
    // tracker solves the group itself (its FailoverSolver starts it afresh with new ids).
    if (expired_runs_.size() > 0 && expired_runs_.contains(runKey(stream, message.run(), tracker))) {
      ++summary_.refused_expired;
      warnings_.print("expired_run", [&] {
        return "refused: " + where() + ": this run expired here after " +
               app::formatSeconds(options_.limits.idle_timeout_s) +
               " s without a frame (--stream-timeout); the tracker solves it (counted: refused_expired)";
      });
      return nullptr;
    }
    if (solvers_.size() >= options_.limits.max_streams) {
      ++summary_.refused_streams;
      warnings_.print("refused_stream", [&] {
        return "refused: " + where() + ": this solver holds its limit of " +
               std::to_string(options_.limits.max_streams) +
               " streams (--max-streams); the tracker solves it (counted: refused_streams)";
      });
      return nullptr;
    }
    it = solvers_.try_emplace(stream).first;
  }
  StreamSolver& s = it->second;
  if (!s.solver || s.run != message.run() || !(s.tracker == tracker)) {
    // A new run of the stream whose end we did not see, or another tracker's (a restarted one,
    // whose runs start at 0 again): start afresh.
    if (s.solver) ++summary_.runs_replaced;
    const ClassGroup& group = configuration_->group;
    s.solver = std::make_unique<ClassSolver>(group, groupConfig(configuration_->tracker, group));
    s.run = message.run();
    s.tracker = tracker;
    s.since_state = 0;
  }
  s.last_frame = std::chrono::steady_clock::now();
  return s.solver.get();
}

void SolverNode::endStream(const msg::GroupFrame& message, const dds::WriterId& tracker) {
  const auto it = solvers_.find(message.stream().to_string());
  if (it == solvers_.end() || !(it->second.tracker == tracker)) return;  // not that tracker's
  ++summary_.runs_ended;
  forget(message.stream().to_string());
}

void SolverNode::forget(const std::string& stream) {
  solvers_.erase(stream);
  // Free the stream's instance on the answers' topic (a writer holds a bounded number at once).
  msg::GroupTracks key;
  key.stream(stream);
  tracks_->unregisterWhenAcknowledged(key);
  if (states_) {
    msg::GroupState state_key;
    state_key.stream(stream);
    states_->unregisterWhenAcknowledged(state_key);
  }
}

void SolverNode::expireIdleStreams(std::chrono::steady_clock::time_point now) {
  if (!options_.limits.expires() || now < next_expiry_check_) return;
  const auto timeout = options_.limits.idleTimeout();
  next_expiry_check_ = now + std::min<std::chrono::steady_clock::duration>(timeout / 4, std::chrono::milliseconds(100));
  std::vector<std::tuple<std::string, std::uint32_t, dds::WriterId>> idle;
  for (const auto& [stream, s] : solvers_)
    if (now - s.last_frame >= timeout) idle.emplace_back(stream, s.run, s.tracker);
  for (const auto& [stream, run, tracker] : idle) {
    ++summary_.expired_streams;
    warnings_.print("expired", [&, &stream = stream, &run = run] {
      return "stream '" + stream + "' run " + std::to_string(run) + ": no frame for " +
             app::formatSeconds(options_.limits.idle_timeout_s) +
             " s (--stream-timeout), its solver dropped; later frames of this run are refused";
    });
    expired_runs_.insert(runKey(stream, run, tracker));
    forget(stream);
  }
}

nlohmann::json toJson(const SolverSummary& summary) {
  return {{"group", summary.group},
          {"solver_id", summary.solver_id},
          {"domain", summary.domain},
          {"config_fingerprint", summary.config_fingerprint},
          {"config_source", summary.config_source},
          {"solved", summary.solved},
          {"batches", summary.batches},
          {"invalid", summary.invalid},
          {"refused_frames", summary.refused_frames},
          {"refused_batches", summary.refused_batches},
          {"refused_configurations", summary.refused_configurations},
          {"publish_failures", summary.publish_failures},
          {"states_published", summary.states_published},
          {"resumed", summary.resumed},
          {"refused_resumes", summary.refused_resumes},
          {"streams", summary.streams},
          {"runs_ended", summary.runs_ended},
          {"runs_replaced", summary.runs_replaced},
          {"expired_streams", summary.expired_streams},
          {"refused_streams", summary.refused_streams},
          {"refused_expired", summary.refused_expired},
          {"log_lines_held_back", summary.log_lines_held_back},
          {"activated", summary.activated}};
}

}  // namespace cort::service
