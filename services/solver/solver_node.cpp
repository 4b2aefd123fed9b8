#include "solver_node.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <numeric>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::service {

namespace {

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

// The group named `name` of the configuration; checked before any DDS entity exists.
ClassGroup findGroup(const TrackerConfig& config, const std::string& name) {
  const ClassNames classes(config.classes);
  try {
    return findClassGroup(makeClassGroups(config, classes), classes, name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--group: ") + e.what());
  }
}

}  // namespace

SolverNode::SolverNode(SolverNodeOptions options)
    : options_(std::move(options)),
      log_(options_.log ? *options_.log : std::cerr),
      group_(findGroup(options_.config, options_.group)),
      participant_("cort-solver", options_.domain) {
  tracks_ = std::make_unique<TracksWriter>(participant_, dds::topic::groupTracks(group_.name), dds::groupQos());
  status_writer_ = std::make_unique<StatusWriter>(participant_, dds::topic::kSolverStatus, dds::solverStatusQos());
  frames_ = std::make_unique<FramesReader>(participant_, dds::topic::groupFrames(group_.name), dds::groupQos(), 1024);
  if (options_.busy_poll) frames_->setWaitMode(dds::WaitMode::Spin);

  const std::string host = hostName();
  status_.solver_id(host + ":" + std::to_string(::getpid()) + ":" + group_.name);
  status_.group(group_.name);
  status_.host(host);
  status_.frames_solved(0);
  summary_.group = group_.name;
  summary_.solver_id = status_.solver_id();
  summary_.domain = participant_.domainId();
  // active=false until this solver is matched both ways (a tracker's group-frames writer and
  // group-tracks reader): a tracker hands a group back to a solver only once it is active.
  announce(false);
}

SolverNode::~SolverNode() = default;

bool SolverNode::stopping() const { return stop_ || dds::shutdownRequested(); }

void SolverNode::announce(bool active) {
  status_.active(active);
  if (!status_writer_->write(status_))
    log_ << "cort-solver: warning: cannot publish " << dds::topic::kSolverStatus << "\n";
}

void SolverNode::run() {
  if (options_.progress)
    log_ << "cort-solver: domain " << summary_.domain << ", group " << group_.name << ", solver_id "
         << summary_.solver_id << "\n";
  bool active = false;
  while (!stopping()) {
    if (!active && frames_->matchedWriters() > 0 && tracks_->matchedReaders() > 0) {
      active = true;
      summary_.activated = true;
      announce(true);
      if (options_.progress) log_ << "cort-solver: a tracker is matched both ways; active\n";
    }
    auto message = frames_->take(std::chrono::milliseconds(active ? 100 : 10));
    if (message) solve(*message);
    tracks_->unregisterAcknowledged();  // the ended streams' instances (endStream)
  }
  if (tracks_->matchedReaders() > 0) tracks_->waitForAcknowledgments(std::chrono::seconds(2));
  summary_.streams = solvers_.size();
}

void SolverNode::solve(const msg::GroupFrame& message) {
  if (message.end_of_stream()) {
    endStream(message);
    return;
  }
  Frame frame;
  try {
    if (message.group() != group_.name)
      throw std::invalid_argument(dds::topic::groupFrames(group_.name) + " frame " + std::to_string(message.frame()) +
                                  ": group is '" + message.group() + "'");
    frame = dds::toGroupFrame(message, &index_);
  } catch (const std::invalid_argument& e) {
    if (++summary_.invalid <= 100) log_ << "cort-solver: skipped: " << e.what() << "\n";
    return;
  }
  ClassSolver& solver = solverOf(message);
  local_.resize(frame.detections.size());
  std::iota(local_.begin(), local_.end(), 0);
  std::vector<TrackReport> reports = solver.step(frame, local_);
  for (TrackReport& r : reports)
    if (r.detection_index >= 0) r.detection_index = index_[static_cast<std::size_t>(r.detection_index)];
  msg::GroupTracks answer =
      dds::toGroupTracksMessage(reports, solver.timings(), message.stream(), group_.name, message.frame());
  answer.run(message.run());
  if (!tracks_->write(answer)) {
    ++summary_.publish_failures;
    log_ << "cort-solver: warning: cannot publish tracks of frame " << message.frame() << "\n";
  }
  ++summary_.solved;
}

ClassSolver& SolverNode::solverOf(const msg::GroupFrame& message) {
  StreamSolver& s = solvers_[message.stream()];
  if (!s.solver || s.run != message.run()) {
    // A new run of the stream whose end we did not see (or a restarted tracker): start afresh.
    if (s.solver) ++summary_.runs_replaced;
    s.solver = std::make_unique<ClassSolver>(group_, groupConfig(options_.config, group_));
    s.run = message.run();
  }
  return *s.solver;
}

void SolverNode::endStream(const msg::GroupFrame& message) {
  if (solvers_.erase(message.stream()) == 0) return;
  ++summary_.runs_ended;
  // Free the stream's instance on the answers' topic (an endpoint holds kMaxStreams at once).
  msg::GroupTracks key;
  key.stream(message.stream());
  tracks_->unregisterWhenAcknowledged(key);
}

nlohmann::json toJson(const SolverSummary& summary) {
  return {{"group", summary.group},
          {"solver_id", summary.solver_id},
          {"domain", summary.domain},
          {"solved", summary.solved},
          {"invalid", summary.invalid},
          {"publish_failures", summary.publish_failures},
          {"streams", summary.streams},
          {"runs_ended", summary.runs_ended},
          {"runs_replaced", summary.runs_replaced},
          {"activated", summary.activated}};
}

}  // namespace cort::service
