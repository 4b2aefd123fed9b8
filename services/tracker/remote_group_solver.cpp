#include "remote_group_solver.hpp"

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <utility>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/qos.hpp"

namespace cort::service {

namespace fdds = eprosima::fastdds::dds;

namespace {
// Matching is discovered separately on each side: a new solver seen matched from here may not
// have matched us yet, and its first answers would be lost. Wait this long before handing back.
constexpr auto kHandBackDelay = std::chrono::milliseconds(1500);
}  // namespace

// --- SolverMonitor -------------------------------------------------------------------------------

SolverMonitor::SolverMonitor(dds::Participant& participant) : participant_(participant) {
  fdds::Topic& topic = participant_.topic<msg::SolverStatusPubSubType>(dds::topic::kSolverStatus);
  subscriber_ = participant_.get().create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) throw std::runtime_error("cannot create subscriber for cort/solver_status");
  reader_ = subscriber_->create_datareader(
      &topic, dds::readerQos(*subscriber_, dds::topic::kSolverStatus, dds::solverStatusQos()), &listener_);
  if (reader_ == nullptr) {
    participant_.get().delete_subscriber(subscriber_);
    throw std::runtime_error("cannot create reader for cort/solver_status");
  }
}

SolverMonitor::~SolverMonitor() {
  subscriber_->delete_datareader(reader_);
  participant_.get().delete_subscriber(subscriber_);
}

bool SolverMonitor::lost(const std::string& group) const {
  std::lock_guard<std::mutex> lock(listener_.mutex);
  const auto it = listener_.alive.find(group);
  return it != listener_.alive.end() && it->second.empty();
}

void SolverMonitor::Listener::on_data_available(fdds::DataReader* reader) {
  fdds::SampleInfo info;
  msg::SolverStatus sample;
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::lock_guard<std::mutex> lock(mutex);
    group_of[info.publication_handle] = sample.group();
    if (sample.active()) alive[sample.group()].insert(info.publication_handle);
  }
}

void SolverMonitor::Listener::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex);
  const auto it = group_of.find(status.last_publication_handle);
  if (it == group_of.end()) return;  // not announced yet: on_data_available will add it
  if (status.not_alive_count_change > 0 || status.alive_count_change < 0) {
    alive[it->second].erase(status.last_publication_handle);
  } else if (status.alive_count_change > 0) {
    alive[it->second].insert(status.last_publication_handle);
  }
}

// --- RemoteStats ---------------------------------------------------------------------------------

void RemoteStats::print(const std::string& line) {
  std::lock_guard<std::mutex> lock(log_mutex);
  std::ostream& out = log != nullptr ? *log : std::cerr;
  out << line << "\n";
  out.flush();
}

// --- GroupLink -----------------------------------------------------------------------------------

GroupLink::GroupLink(dds::Participant& participant, const std::string& group, const SolverMonitor& monitor,
                     dds::WaitMode wait_mode)
    : group_(group),
      monitor_(monitor),
      frames_(participant, dds::topic::groupFrames(group), dds::groupQos()),
      tracks_(participant, dds::topic::groupTracks(group), dds::groupQos(), 1024) {
  tracks_.setWaitMode(wait_mode);
}

bool GroupLink::waitForSolver(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!frames_.waitForReaders(1, timeout)) return false;
  return tracks_.waitForWriters(1, deadline - std::chrono::steady_clock::now());
}

bool GroupLink::alive() const { return frames_.matchedReaders() > 0 && !monitor_.lost(group_); }

std::int32_t GroupLink::generation() const {
  fdds::PublicationMatchedStatus status;
  frames_.get().get_publication_matched_status(status);
  return status.total_count;
}

std::int32_t GroupLink::writerGeneration() const {
  fdds::SubscriptionMatchedStatus status;
  tracks_.get().get_subscription_matched_status(status);
  return status.total_count;
}

std::optional<msg::GroupTracks> GroupLink::await(const std::string& stream, std::int64_t frame,
                                                 std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return std::nullopt;
    auto m = tracks_.take(deadline - now);
    if (!m) return std::nullopt;
    if (m->stream() == stream && m->frame() == frame) return m;
    // A late answer to a frame that was already solved locally: drop it.
  }
}

// --- RemoteGroupSolver ---------------------------------------------------------------------------

RemoteGroupSolver::RemoteGroupSolver(GroupLink& link, std::string stream, LocalFactory make_local,
                                     std::chrono::milliseconds timeout, RemoteStats& stats)
    : link_(link), stream_(std::move(stream)), make_local_(std::move(make_local)), timeout_(timeout), stats_(stats) {}

std::size_t RemoteGroupSolver::trackCount() const { return local_ ? local_->trackCount() : live_; }

void RemoteGroupSolver::switchBackend() {
  retired_.clear();
  for (const TrackReport& r : out_) {
    if (r.state == TrackState::Deleted) continue;
    TrackReport gone = r;
    gone.state = TrackState::Deleted;
    gone.detection_index = -1;
    retired_.push_back(gone);
  }
  id_offset_ = max_id_;
  live_ = 0;
}

void RemoteGroupSolver::emit(const std::vector<TrackReport>& reports) {
  out_.swap(retired_);
  retired_.clear();
  live_ = 0;
  for (TrackReport r : reports) {
    r.id += id_offset_;
    if (r.id > max_id_) max_id_ = r.id;
    if (r.state != TrackState::Deleted) ++live_;
    out_.push_back(r);
  }
}

void RemoteGroupSolver::failover(const Frame& frame, const std::string& reason) {
  switchBackend();
  local_ = make_local_();
  generation_at_failover_ = link_.generation();
  writer_generation_at_failover_ = link_.writerGeneration();
  back_since_.reset();
  const auto n = ++stats_.failovers;
  stats_.print("cort-tracker: failover #" + std::to_string(n) + ": group " + link_.group() + ", stream '" + stream_ +
               "', frame " + std::to_string(frame.number) + ": " + reason +
               "; solving it locally from this frame (the group's tracks restart empty)");
}

void RemoteGroupSolver::submit(const Frame& frame, const std::vector<int>& detections) {
  submitted_frame_ = frame.number;
  send_problem_.clear();
  if (local_) {
    const auto now = std::chrono::steady_clock::now();
    const bool back = link_.generation() > generation_at_failover_ &&
                      link_.writerGeneration() > writer_generation_at_failover_ && link_.alive();
    if (!back) back_since_.reset();
    else if (!back_since_) back_since_ = now;
    if (!back || now - *back_since_ < kHandBackDelay) return;  // step() solves it locally
    // A solver (re)appeared: hand the group back to it, starting empty again.
    switchBackend();
    local_.reset();
    const auto n = ++stats_.handbacks;
    stats_.print("cort-tracker: hand-back #" + std::to_string(n) + ": group " + link_.group() + ", stream '" +
                 stream_ + "', frame " + std::to_string(frame.number) +
                 ": a remote solver is back; it solves the group from this frame (tracks restart empty)");
  }
  if (!link_.alive()) {
    send_problem_ = "the remote solver is gone (liveliness lost or unmatched)";
  } else if (!link_.send(dds::toGroupFrameMessage(frame, detections, stream_, link_.group()))) {
    send_problem_ = "cannot publish " + dds::topic::groupFrames(link_.group());
  }
}

const std::vector<TrackReport>& RemoteGroupSolver::solveLocally(const Frame& frame, const std::vector<int>& detections) {
  emit(local_->step(frame, detections));
  timings_ = local_->timings();
  return out_;
}

const std::vector<TrackReport>& RemoteGroupSolver::step(const Frame& frame, const std::vector<int>& detections) {
  if (submitted_frame_ != frame.number) submit(frame, detections);
  submitted_frame_.reset();
  if (local_) return solveLocally(frame, detections);
  std::string problem = send_problem_;
  if (problem.empty()) {
    if (auto answer = link_.await(stream_, frame.number, std::chrono::steady_clock::now() + timeout_)) {
      try {
        std::vector<TrackReport> reports = dds::toGroupReports(*answer, &timings_);
        for (const TrackReport& r : reports) {
          if (r.detection_index >= 0 &&
              !std::binary_search(detections.begin(), detections.end(), static_cast<int>(r.detection_index)))
            throw std::invalid_argument(dds::topic::groupTracks(link_.group()) + " frame " +
                                        std::to_string(frame.number) + ": detection_index " +
                                        std::to_string(r.detection_index) + " is not one of the group's detections");
        }
        emit(reports);
        ++stats_.remote_frames;
        return out_;
      } catch (const std::invalid_argument& e) {
        problem = std::string("invalid answer: ") + e.what();
      }
    } else {
      problem = "no answer within " + std::to_string(timeout_.count()) + " ms";
    }
  }
  failover(frame, problem);
  return solveLocally(frame, detections);
}

}  // namespace cort::service
