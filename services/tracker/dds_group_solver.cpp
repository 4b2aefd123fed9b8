#include "dds_group_solver.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"

namespace cort::service {

namespace fdds = eprosima::fastdds::dds;

namespace {
// Matching is discovered separately on each side: a new solver seen matched from here may not
// have matched us yet, and its first answers would be lost. Wait this long before handing back.
constexpr auto kHandBackDelay = std::chrono::milliseconds(1500);
constexpr std::size_t kMaxReported = 1024;
}  // namespace

// --- SolverMonitor -------------------------------------------------------------------------------

SolverMonitor::SolverMonitor(dds::Participant& participant, std::uint64_t fingerprint, std::set<std::string> groups,
                             Report report)
    : fingerprint_(fingerprint), participant_(participant) {
  listener_.fingerprint = fingerprint;
  listener_.groups = std::move(groups);
  listener_.report = std::move(report);
  listener_.participant = &participant_;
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

bool SolverMonitor::usable(const std::string& group) const {
  std::lock_guard<std::mutex> lock(listener_.mutex);
  const auto it = listener_.alive.find(group);
  return it != listener_.alive.end() && !it->second.empty();
}

std::string SolverMonitor::unusableReason(const std::string& group) const {
  std::lock_guard<std::mutex> lock(listener_.mutex);
  const auto it = listener_.refused.find(group);
  if (it != listener_.refused.end()) return it->second;
  return "the remote solver is gone (liveliness lost or unmatched)";
}

bool SolverMonitor::waitForAnnouncement(const std::string& group, std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock<std::mutex> lock(listener_.mutex);
  return listener_.changed.wait_until(lock, deadline, [&] {
    const auto it = listener_.alive.find(group);
    return (it != listener_.alive.end() && !it->second.empty()) || listener_.refused.count(group) != 0;
  });
}

void SolverMonitor::Listener::on_data_available(fdds::DataReader* reader) {
  fdds::SampleInfo info;
  msg::SolverStatus sample;
  dds::detail::RefusalSink refused_here;  // what GuardedType refuses in these takes
  dds::detail::RefusalSink* const outer = std::exchange(dds::detail::refusal_sink, &refused_here);
  while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::string line;
    try {
      dds::validate(sample);
      // The same configuration has the same groups: another group is a broken or hostile peer.
      if (sample.config_fingerprint() == fingerprint && groups.count(sample.group()) == 0)
        throw std::invalid_argument(std::string(dds::topic::kSolverStatus) + " solver " +
                                    dds::printable(sample.solver_id().c_str()) + ": group '" +
                                    dds::printable(sample.group()) + "' is none of this tracker's groups");
    } catch (const std::invalid_argument& e) {
      const std::uint64_t n = ++invalid;
      if ((n & (n - 1)) == 0 && report)
        report("cort-tracker: warning: ignored: " + std::string(e.what()) + " (" + std::to_string(n) + " so far)");
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      const bool matches = sample.config_fingerprint() == fingerprint;
      // Only this tracker's groups are kept: a peer inventing group names grows nothing here.
      const bool known = groups.count(sample.group()) != 0;
      if (known) solvers[info.publication_handle] = {sample.group(), matches};
      if (matches) {
        if (sample.active()) alive[sample.group()].insert(info.publication_handle);
      } else {
        const std::string theirs = sample.config_fingerprint() == 0
                                       ? std::string("no configuration (fingerprint 0)")
                                       : "configuration " + config::formatFingerprint(sample.config_fingerprint());
        const std::string id = sample.solver_id().to_string();
        if (known) {
          alive[sample.group()].erase(info.publication_handle);
          refused[sample.group()] = "solver " + id + " runs " + theirs + ", not this tracker's " +
                                    config::formatFingerprint(fingerprint);
        }
        // Logged once per solver id; past kMaxReported ids (a peer inventing them) no more lines.
        if (reported.size() < kMaxReported && reported.insert(id).second)
          line = "cort-tracker: error: cort-solver " + id + " (group " + dds::printable(sample.group()) + ") runs " +
                 theirs + ", not this tracker's configuration " + config::formatFingerprint(fingerprint) +
                 "; it is not used" + (known ? " and group " + sample.group() + " is solved here" : std::string()) +
                 ": start cort-solver without -c to adopt the tracker's configuration";
      }
    }
    changed.notify_all();
    if (!line.empty() && report) report(line);
  }
  dds::detail::refusal_sink = outer;
  if (auto r = refusals.add(refused_here.count, std::move(refused_here.reason), dds::topic::kSolverStatus))
    participant->reportSampleRefusal(*r);
}

void SolverMonitor::Listener::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = solvers.find(status.last_publication_handle);
    if (it == solvers.end()) return;  // not announced yet: on_data_available will add it
    if (status.not_alive_count_change > 0 || status.alive_count_change < 0) {
      alive[it->second.group].erase(status.last_publication_handle);
    } else if (status.alive_count_change > 0 && it->second.matches) {
      alive[it->second.group].insert(status.last_publication_handle);
    }
  }
  changed.notify_all();
}

// --- GroupLink -----------------------------------------------------------------------------------

GroupLink::GroupLink(dds::Participant& participant, const std::string& group, const SolverMonitor& monitor,
                     dds::WaitMode wait_mode, std::int32_t max_streams, bool states)
    : group_(group),
      monitor_(monitor),
      frames_(participant, dds::topic::groupFrames(group), dds::groupQos().withMaxStreams(max_streams)),
      tracks_(participant, dds::topic::groupTracks(group), dds::groupQos().withMaxStreams(max_streams), 1024) {
  tracks_.setWaitMode(wait_mode);
  // A short queue: states come every few frames, and take() drains it at every answered frame.
  if (states)
    states_ = std::make_unique<dds::Reader<msg::GroupState, msg::GroupStatePubSubType>>(
        participant, dds::topic::groupState(group), dds::groupStateQos().withMaxStreams(max_streams), 16);
}

void GroupLink::takeStates() {
  while (auto m = states_->take(std::chrono::nanoseconds(0))) {
    const std::string stream = m->stream().to_string();
    // The cheap checks first: a state of another group, configuration, stream or run is not
    // worth validating.
    bool ours = m->group() == group_ && m->config_fingerprint() == monitor_.fingerprint();
    if (ours) {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto box = mailboxes_.find(stream);
      ours = box != mailboxes_.end() && box->second.run == m->run();
    }
    if (!ours) {
      ++refused_states_;
      continue;
    }
    try {
      dds::validate(*m);
    } catch (const std::invalid_argument&) {
      ++refused_states_;
      continue;
    }
    HeldStates& held = held_[stream];
    if (held.run != m->run()) held = HeldStates{m->run(), {}};
    auto& newest = held.newest;
    const auto at = std::find_if(newest.begin(), newest.end(),
                                 [&](const msg::GroupState& s) { return s.last_frame() >= m->last_frame(); });
    if (at != newest.end() && at->last_frame() == m->last_frame()) {
      *at = std::move(*m);  // (a duplicate solver's, or a repeat)
    } else {
      newest.insert(at, std::move(*m));
    }
    while (newest.size() > kStatesPerStream) newest.pop_front();
  }
}

const std::deque<msg::GroupState>* GroupLink::heldStates(const std::string& stream, std::uint32_t run) {
  takeStates();
  const auto it = held_.find(stream);
  return it == held_.end() || it->second.run != run ? nullptr : &it->second.newest;
}

std::optional<GroupSnapshot> GroupLink::stateBefore(const std::string& stream, std::uint32_t run, std::int64_t frame) {
  if (!states_) return std::nullopt;
  std::lock_guard<std::mutex> lock(states_mutex_);
  if (const auto* newest = heldStates(stream, run))
    for (auto s = newest->rbegin(); s != newest->rend(); ++s)
      if (!s->stepped() || s->last_frame() < frame) return dds::toGroupSnapshot(*s);
  return std::nullopt;
}

std::optional<std::int64_t> GroupLink::stateFrameAtMost(const std::string& stream, std::uint32_t run,
                                                        std::int64_t frame) {
  if (!states_) return std::nullopt;
  std::lock_guard<std::mutex> lock(states_mutex_);
  if (const auto* newest = heldStates(stream, run))
    for (auto s = newest->rbegin(); s != newest->rend(); ++s)
      if (s->stepped() && s->last_frame() <= frame) return s->last_frame();
  return std::nullopt;
}

bool GroupLink::waitForSolver(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!frames_.waitForReaders(1, timeout)) return false;
  if (!tracks_.waitForWriters(1, deadline - std::chrono::steady_clock::now())) return false;
  return monitor_.waitForAnnouncement(group_, deadline);
}

bool GroupLink::alive() const { return frames_.matchedReaders() > 0 && monitor_.usable(group_); }

std::string GroupLink::unavailableReason() const {
  if (frames_.matchedReaders() == 0) return "the remote solver is gone (unmatched)";
  return monitor_.unusableReason(group_);
}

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

bool GroupLink::send(msg::GroupFrame& message) {
  message.config_fingerprint(monitor_.fingerprint());
  const std::string stream = message.stream().to_string();
  {
    // In flight before the answer can come (another stream's waiter may take it at once).
    std::lock_guard<std::mutex> lock(mutex_);
    Mailbox& box = mailboxes_[stream];
    if (box.run != message.run()) box = Mailbox{message.run(), {}, {}};
    if (box.unanswered.size() + box.answers.size() + message.frames().size() > kMaxInFlight) return false;
    for (const msg::GroupFrameEntry& e : message.frames()) box.unanswered.push_back(e.frame());
  }
  if (frames_.write(message)) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto box = mailboxes_.find(stream);
  if (box == mailboxes_.end() || box->second.run != message.run()) return false;
  std::deque<std::int64_t>& unanswered = box->second.unanswered;
  for (auto e = message.frames().rbegin(); e != message.frames().rend(); ++e)
    if (!unanswered.empty() && unanswered.back() == e->frame()) unanswered.pop_back();
  return false;
}

void GroupLink::deliver(msg::GroupTracks&& message) {
  auto& entries = message.frames();
  const std::uint64_t answers = std::max<std::size_t>(entries.size(), 1);
  try {
    dds::validateBatch(message);  // each answer's own fields are checked when it is awaited
  } catch (const std::invalid_argument&) {
    refused_answers_ += answers;
    return;
  }
  const auto box = mailboxes_.find(message.stream().to_string());
  if (box == mailboxes_.end() || box->second.run != message.run() || entries.empty()) {
    refused_answers_ += answers;
    return;
  }
  // Only the answer to the stream's oldest frame in flight, of its run: anything else is late, a
  // duplicate, out of order or made up, and holding it could grow without bound.
  for (msg::GroupTracksEntry& e : entries) {
    if (box->second.unanswered.empty() || box->second.unanswered.front() != e.frame()) {
      ++refused_answers_;
      continue;
    }
    box->second.unanswered.pop_front();
    box->second.answers.push_back(std::move(e));
  }
}

void GroupLink::abandon(const std::string& stream) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto box = mailboxes_.find(stream);
  if (box == mailboxes_.end()) return;
  box->second.unanswered.clear();
  box->second.answers.clear();
}

void GroupLink::endStream(const std::string& stream, std::uint32_t run) {
  {
    std::lock_guard<std::mutex> states_lock(states_mutex_);
    held_.erase(stream);
    std::lock_guard<std::mutex> lock(mutex_);
    mailboxes_.erase(stream);
  }
  msg::GroupFrame end;
  end.stream(stream);
  end.run(run);
  end.group(group_);
  end.end_of_stream(true);
  end.config_fingerprint(monitor_.fingerprint());  // a solver refuses frames of another configuration
  // Best effort: a solver that misses it starts afresh on the next run's first frame anyway.
  if (frames_.matchedReaders() > 0) (void)frames_.write(end);
  frames_.unregisterWhenAcknowledged(end);  // free the stream's instance
}

std::optional<msg::GroupTracksEntry> GroupLink::await(const std::string& stream, std::uint32_t run, std::int64_t frame,
                                                 std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    // Looked up each time: endStream may erase it (the stream's run ended meanwhile).
    const auto it = mailboxes_.find(stream);
    if (it == mailboxes_.end() || it->second.run != run) return std::nullopt;
    std::deque<msg::GroupTracksEntry>& box = it->second.answers;
    if (!box.empty()) {
      // The answers come in send order, and the caller awaits its oldest frame in flight.
      msg::GroupTracksEntry m = std::move(box.front());
      box.pop_front();
      if (m.frame() == frame) return m;
      ++refused_answers_;  // (not the awaited frame: the caller skipped one; cannot happen)
      continue;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return std::nullopt;
    if (taking_) {
      // Another stream's waiter takes from the reader and routes our answer here.
      mail_.wait_until(lock, deadline);
      continue;
    }
    taking_ = true;
    lock.unlock();
    std::optional<msg::GroupTracks> m;
    try {
      m = tracks_.take(deadline - now);
    } catch (...) {
      lock.lock();
      taking_ = false;
      mail_.notify_all();
      throw;
    }
    lock.lock();
    taking_ = false;
    if (m) deliver(std::move(*m));
    mail_.notify_all();  // mail for others, or the reader is free to take
  }
}

// --- DdsGroupSolver ------------------------------------------------------------------------------

DdsGroupSolver::DdsGroupSolver(GroupLink& link, std::string stream, std::uint32_t run, std::chrono::milliseconds timeout)
    : link_(link), stream_(std::move(stream)), run_(run), timeout_(timeout) {
  dds::checkStreamName(stream_);
  batch_.stream(stream_);
  batch_.group(link_.group());
  batch_.run(run_);
}

void DdsGroupSolver::fail(const std::string& reason) {
  // The generation that failed is the one that answered last: a solver restarted before this
  // failure was noticed (cort-tracker --spawn-solvers restarts one within a second) is already
  // newer and gets the group back. Before any answer, the generation seen now.
  generation_at_failure_ = answered_ ? answered_generation_ : link_.generation();
  writer_generation_at_failure_ = answered_ ? answered_writer_generation_ : link_.writerGeneration();
  answered_ = false;
  back_since_.reset();
  throw SolverUnavailable(reason);
}

bool DdsGroupSolver::ready() {
  const bool back = link_.generation() > generation_at_failure_ &&
                    link_.writerGeneration() > writer_generation_at_failure_ && link_.alive();
  if (!back) {
    back_since_.reset();
    return false;
  }
  const auto now = std::chrono::steady_clock::now();
  if (!back_since_) back_since_ = now;
  return now - *back_since_ >= kHandBackDelay;
}

std::optional<GroupSnapshot> DdsGroupSolver::stateBefore(std::int64_t frame) {
  return link_.stateBefore(stream_, run_, frame);
}

std::optional<std::int64_t> DdsGroupSolver::stateFrameAtMost(std::int64_t frame) {
  return link_.stateFrameAtMost(stream_, run_, frame);
}

bool DdsGroupSolver::resumeFrom(const GroupSnapshot& state) {
  if (!link_.readsStates()) return false;
  resume_ = dds::toGroupStateMessage(state, stream_, run_, link_.group(), link_.fingerprint());
  return true;
}

void DdsGroupSolver::submit(const Frame& frame, const std::vector<int>& detections) {
  if (!link_.alive()) {
    // The buffered frames will not be answered: their steps fail at once instead of timing out.
    if (!batch_.frames().empty() && send_failure_.empty()) send_failure_ = link_.unavailableReason();
    batch_.frames().clear();
    batch_.resume().clear();
    resume_.reset();
    batch_detections_ = 0;
    fail(link_.unavailableReason());
  }
  if (in_flight_.size() >= GroupLink::kMaxInFlight)
    fail("more than " + std::to_string(GroupLink::kMaxInFlight) + " frames in flight");
  // A batch never exceeds the receiver's limits (dds::validate(GroupFrame)); one frame alone
  // always fits (the Tracker refuses frames over kMaxDetections).
  if (batch_.frames().size() >= dds::kMaxBatchFrames || batch_detections_ + detections.size() > dds::kMaxDetections)
    flush();
  if (resume_) {
    // The state goes with the first frame it precedes, at the head of a batch.
    flush();
    batch_.resume().push_back(std::move(*resume_));
    resume_.reset();
  }
  batch_.frames().push_back(dds::toGroupFrameEntry(frame, detections));
  batch_detections_ += detections.size();
  in_flight_.push_back(frame.number);
}

void DdsGroupSolver::flush() {
  if (batch_.frames().empty()) return;
  if (send_failure_.empty() && !link_.send(batch_))
    send_failure_ = "cannot publish " + dds::topic::groupFrames(link_.group());
  batch_.frames().clear();
  batch_.resume().clear();
  batch_detections_ = 0;
}

void DdsGroupSolver::failStep(const std::string& reason) {
  in_flight_.clear();  // the solver's tracks are lost, and with them the frames in flight
  batch_.frames().clear();
  batch_.resume().clear();
  resume_.reset();
  batch_detections_ = 0;
  send_failure_.clear();
  link_.abandon(stream_);
  fail(reason);
}

const std::vector<TrackReport>& DdsGroupSolver::step(const Frame& frame, const std::vector<int>& detections) {
  if (in_flight_.empty()) submit(frame, detections);
  if (in_flight_.front() != frame.number)
    throw std::logic_error("DdsGroupSolver::step: frame " + std::to_string(frame.number) +
                           " is not the oldest frame in flight " + std::to_string(in_flight_.front()));
  flush();  // when the Tracker did not (a step without submit, or submit + step)
  if (!send_failure_.empty()) failStep(send_failure_);
  in_flight_.pop_front();
  auto answer = link_.await(stream_, run_, frame.number, std::chrono::steady_clock::now() + timeout_);
  if (!answer) failStep("no answer within " + std::to_string(timeout_.count()) + " ms");
  StageTimings timings;
  std::vector<TrackReport> checked;
  try {
    checked = dds::toGroupReports(*answer, link_.group(), &timings);
    // Built only for an error: this runs for every group of every frame.
    const auto where = [&] {
      return dds::topic::groupTracks(link_.group()) + " frame " + std::to_string(frame.number) + ": ";
    };
    for (std::size_t i = 0; i < checked.size(); ++i) {
      const TrackReport& r = checked[i];
      // The Tracker's merge relies on ascending local ids.
      if (i > 0 && r.id <= checked[i - 1].id)
        throw std::invalid_argument(where() + "track ids are not ascending (" + std::to_string(checked[i - 1].id) +
                                    " then " + std::to_string(r.id) + ")");
      if (r.detection_index >= 0 &&
          !std::binary_search(detections.begin(), detections.end(), static_cast<int>(r.detection_index)))
        throw std::invalid_argument(where() + "detection_index " + std::to_string(r.detection_index) +
                                    " is not one of the group's detections");
    }
  } catch (const std::invalid_argument& e) {
    failStep(std::string("invalid answer: ") + e.what());
  }
  // Only a valid answer replaces the last one (a failure leaves it for the FailoverSolver).
  if (!answered_) {  // once per solver that answers, not per frame
    answered_ = true;
    answered_generation_ = link_.generation();
    answered_writer_generation_ = link_.writerGeneration();
  }
  reports_ = std::move(checked);
  timings_ = timings;
  live_ = 0;
  for (const TrackReport& r : reports_)
    if (r.state != TrackState::Deleted) ++live_;
  return reports_;
}

}  // namespace cort::service
