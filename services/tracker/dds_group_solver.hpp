#pragma once
// The DDS transport of remote class groups (cort-tracker --remote-groups): a cort::RemoteGroupSolver
// whose submit() publishes the group's detections to a cort-solver process
// (cort/group/<group>/frames) and whose step() waits, bounded, for its answer
// (cort/group/<group>/tracks). It is transport only: it maps no ids and never solves a frame
// itself. cort::FailoverSolver (cort/tracker/failover_solver.hpp) wraps it in the Tracker and
// solves locally while it throws cort::SolverUnavailable.
//
// It throws when the answer does not come within the timeout, when the answer is invalid, and
// when the solver is known to be gone or unusable (its cort/solver_status writer lost
// liveliness, it announced another configuration, or no group-frames reader is matched). It is
// ready() to take the group back once a new solver is there: a new group-frames reader and a new
// group-tracks writer matched since the failure, alive with the tracker's configuration, and seen
// so for kHandBackDelay (so that its answers reach us).
//
// Streams are tracked in parallel, so several streams' requests for one group can be
// outstanding: GroupLink routes the answers to per-stream mailboxes. Each DdsGroupSolver serves
// one run of one stream (GroupFrame.run), and when the run ends GroupLink::endStream tells the
// solver (GroupFrame.end_of_stream) and drops the mailbox.
//
// Pipelining (Tracker::submit / collect): a stream may have several frames in flight (sent, not
// yet answered), at most kMaxInFlight. Batching: submit() only buffers the frame; flush() (the
// Tracker calls it for every group before it waits for any) sends the buffered frames as one
// GroupFrame sample, and so does submit() when the buffer is full (dds::kMaxBatchFrames frames
// or dds::kMaxDetections detections). At a camera's pace every batch is one frame; at full speed
// frames queue and a batch is what queued since the last flush. The per-sample cost (write,
// wake-up, take, acknowledgment) is then paid once per batch instead of once per frame.
//
// A solver answers a stream's frames in the order they were sent, one GroupTracks batch per
// GroupFrame batch (or more, when the tracks would exceed dds::kMaxTracks); the mailbox splits
// a batch into its answers and takes each only when it answers the oldest frame in flight: an
// answer for a frame not in flight (late, for a frame already solved locally; a duplicate;
// another run; a stream this tracker never asked about) or out of order (a later frame in
// flight, before the oldest) is refused and counted (refusedAnswers()), and so is a batch that
// is invalid as a whole (dds::validateBatch: too long, frames not ascending, too many tracks).
// What a mailbox holds is therefore bounded by the frames in flight, whatever a peer sends.
//
// Configuration: a solver is used only when its SolverStatus.config_fingerprint is the
// tracker's (tracker_configuration.hpp). One that announces another configuration is refused: it
// is never alive() nor ready(), so its group is solved locally (and fails over if that solver
// had it), and the SolverMonitor reports it once, naming the solver, both fingerprints and the
// fix. Every GroupFrame carries the tracker's fingerprint, so a solver can refuse it as well.
//
// State recovery (cort-tracker without --no-state-recovery; FailoverSolver, Recovery::On): the
// GroupLink reads the solver's cort/group/<group>/state and holds the newest kStatesPerStream
// states of each stream it sends frames of (validated, of that stream's current run and the
// tracker's configuration; anything else is refused and counted). A DdsGroupSolver serves them
// to its FailoverSolver, and sends the state it is given at a hand-back with the next batch
// (GroupFrame.resume).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/group_state.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/remote_group_solver.hpp"
#include "cortPubSubTypes.h"

namespace cort::service {

// Watches cort/solver_status: which groups have a live remote solver (AUTOMATIC liveliness, 0.5 s)
// running the tracker's configuration.
class SolverMonitor {
 public:
  // Called once per refused solver with the line to log, on a Fast DDS thread: keep it short.
  using Report = std::function<void(const std::string&)>;

  // `fingerprint`: the tracker's configuration; `groups`: the names of its class groups. An
  // announcement for any other group is ignored and counted (invalid): what the monitor keeps
  // grows with this tracker's groups, never with what a peer announces.
  SolverMonitor(dds::Participant& participant, std::uint64_t fingerprint, std::set<std::string> groups, Report report);
  ~SolverMonitor();
  SolverMonitor(const SolverMonitor&) = delete;
  SolverMonitor& operator=(const SolverMonitor&) = delete;

  std::uint64_t fingerprint() const { return fingerprint_; }
  // A solver of `group` announced itself active with the tracker's fingerprint and is alive.
  bool usable(const std::string& group) const;
  // Why `group` has no usable solver: the refused solver and both fingerprints, when one was
  // refused; else "the remote solver is gone (...)".
  std::string unusableReason(const std::string& group) const;
  // Waits until `group` has a usable solver or one was refused; false at `deadline`.
  bool waitForAnnouncement(const std::string& group, std::chrono::steady_clock::time_point deadline) const;
  // Announcements that did not deserialize or fit their type (guarded_type.hpp), and those that
  // failed dds::validate or name none of the tracker's groups (ignored; the 1st, 2nd, 4th...
  // reported).
  std::uint64_t refused() const { return listener_.refusals.count(); }
  std::uint64_t invalid() const { return listener_.invalid.load(); }

 private:
  struct Announced {
    std::string group;
    bool matches = false;  // runs the tracker's configuration
  };
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
    std::uint64_t fingerprint = 0;
    std::set<std::string> groups;
    Report report;
    mutable std::mutex mutex;
    mutable std::condition_variable changed;
    std::map<eprosima::fastrtps::rtps::InstanceHandle_t, Announced> solvers;  // publication handle -> solver
    std::map<std::string, std::set<eprosima::fastrtps::rtps::InstanceHandle_t>> alive;  // group -> usable, live writers
    std::map<std::string, std::string> refused;  // group -> why its last refused solver is not used
    std::set<std::string> reported;             // solver ids refused (and logged) already, kMaxReported at most
    dds::detail::SampleRefusalCounter refusals;
    std::atomic<std::uint64_t> invalid{0};
    dds::Participant* participant = nullptr;  // where refusals are reported
  };
  std::uint64_t fingerprint_;
  dds::Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

// One remote group's DDS endpoints, shared by the DdsGroupSolvers of every stream.
class GroupLink {
 public:
  // `max_streams`: the instances its endpoints hold at once (dds::EndpointQos::max_streams).
  // `states`: read the solver's cort/group/<group>/state (state recovery).
  GroupLink(dds::Participant& participant, const std::string& group, const SolverMonitor& monitor,
            dds::WaitMode wait_mode = dds::WaitMode::Block, std::int32_t max_streams = dds::kDefaultMaxStreams,
            bool states = false);
  const std::string& group() const { return group_; }
  std::uint64_t fingerprint() const { return monitor_.fingerprint(); }
  bool readsStates() const { return states_ != nullptr; }
  // The newest state held of (stream, run) after a frame before `frame`; nothing when none is
  // held. Throws std::invalid_argument when its tracks do not convert (cannot happen for a
  // validated state; the message names the topic).
  std::optional<GroupSnapshot> stateBefore(const std::string& stream, std::uint32_t run, std::int64_t frame);
  // The last_frame of the newest state held of (stream, run) that is at most `frame`.
  std::optional<std::int64_t> stateFrameAtMost(const std::string& stream, std::uint32_t run, std::int64_t frame);
  // States refused: invalid, of another group or configuration, of a stream this tracker sends
  // no frames of or of another of its runs (a peer's, or an earlier tracker's left on a
  // TRANSIENT_LOCAL writer), and those refused by their type support.
  std::uint64_t refusedStates() const {
    return refused_states_.load() + (states_ ? states_->refused() : 0);
  }
  // States held per stream: a failover at frame F needs one before F, and the solver may have
  // published newer ones (for frames in flight) before it died.
  static constexpr std::size_t kStatesPerStream = 4;
  // True once a solver is matched both ways (its frames reader and its tracks writer) and
  // announced: usable, or refused for another configuration (reported by the SolverMonitor).
  bool waitForSolver(std::chrono::milliseconds timeout);
  // A solver is matched, alive and runs the tracker's configuration.
  bool alive() const;
  // Why alive() is false (SolverMonitor::unusableReason).
  std::string unavailableReason() const;
  // Counts group-frames readers ever matched: grows when a solver (re)appears.
  std::int32_t generation() const;
  // Counts group-tracks writers ever matched.
  std::int32_t writerGeneration() const;
  // Frames in flight per stream, at most (the Tracker's pipeline depth is at most this).
  static constexpr std::size_t kMaxInFlight = 64;

  static_assert(kMaxInFlight <= dds::kMaxBatchFrames, "a batch answers at most what is in flight");

  // Publishes a batch with the tracker's configuration fingerprint; its frames are then in
  // flight for its stream and run (a new run forgets the previous run's frames in flight). False,
  // nothing in flight added, when it cannot be published or it would make more than kMaxInFlight
  // frames in flight.
  bool send(msg::GroupFrame& message);
  // The answer for (stream, run, frame), the oldest frame in flight, or nothing by `deadline`
  // (the frame stays in flight). Safe from several threads at once (one per stream): whichever
  // waits takes the answers off the reader and routes each to its stream's mailbox.
  std::optional<msg::GroupTracksEntry> await(const std::string& stream, std::uint32_t run, std::int64_t frame,
                                        std::chrono::steady_clock::time_point deadline);
  // The stream's frames in flight are given up (their answers, if they still come, are refused).
  void abandon(const std::string& stream);
  // Answers refused: for no frame in flight, out of order, or in a batch invalid as a whole
  // (see the header comment).
  std::uint64_t refusedAnswers() const { return refused_answers_.load(); }
  // The stream's run ended (no request of the stream outstanding): tells the solver with a
  // GroupFrame whose end_of_stream is true (and no frame) and forgets the stream's mailbox.
  void endStream(const std::string& stream, std::uint32_t run);
  // Unregisters the ended streams' instances once everything sent is acknowledged.
  void unregisterEndedStreams() { frames_.unregisterAcknowledged(); }
  // Answers refused by their type support (dds::Reader::refused).
  std::uint64_t refused() const { return tracks_.refused(); }

 private:
  void deliver(msg::GroupTracks&& message);  // under mutex_: splits the batch into the mailbox
  void takeStates();                         // under states_mutex_: from the reader into held_
  // Under states_mutex_, after takeStates(): the states held of (stream, run), ascending
  // last_frame; null when none.
  const std::deque<msg::GroupState>* heldStates(const std::string& stream, std::uint32_t run);

  std::string group_;
  const SolverMonitor& monitor_;
  dds::Writer<msg::GroupFrame, msg::GroupFramePubSubType> frames_;
  dds::Reader<msg::GroupTracks, msg::GroupTracksPubSubType> tracks_;
  std::mutex mutex_;
  std::condition_variable mail_;
  bool taking_ = false;  // a waiter is taking from tracks_
  // Per stream that sent a request: its run, the frames in flight not yet answered (in send
  // order) and the answers taken for them, not yet awaited (in the same order).
  struct Mailbox {
    std::uint32_t run = 0;
    std::deque<std::int64_t> unanswered;
    std::deque<msg::GroupTracksEntry> answers;
  };
  std::map<std::string, Mailbox> mailboxes_;
  std::atomic<std::uint64_t> refused_answers_{0};
  // State recovery. Lock order: states_mutex_, then mutex_.
  std::unique_ptr<dds::Reader<msg::GroupState, msg::GroupStatePubSubType>> states_;
  std::mutex states_mutex_;
  struct HeldStates {
    std::uint32_t run = 0;
    std::deque<msg::GroupState> newest;  // ascending last_frame, at most kStatesPerStream
  };
  std::map<std::string, HeldStates> held_;  // streams with a mailbox only
  std::atomic<std::uint64_t> refused_states_{0};
};

class DdsGroupSolver final : public RemoteGroupSolver {
 public:
  DdsGroupSolver(GroupLink& link, std::string stream, std::uint32_t run, std::chrono::milliseconds timeout);

  // Buffers the frame for the next batch (sent by flush(), or here when the buffer is full);
  // several frames may be in flight (pipelining). Throws SolverUnavailable when the solver is
  // gone (the frames sent before stay in flight; those buffered fail at their step) or
  // kMaxInFlight frames are in flight or buffered.
  void submit(const Frame& frame, const std::vector<int>& detections) override;
  // Sends the buffered frames as one GroupFrame batch. Never throws: when the batch cannot be
  // published its frames stay in flight and the step of the first fails (the FailoverSolver then
  // solves them locally, in order).
  void flush() override;
  // Waits for the answer to the oldest frame in flight, which must be `frame` (std::logic_error
  // otherwise); submits it first when nothing is in flight, and flushes what is buffered. Throws
  // SolverUnavailable on timeout, an invalid answer or a batch that could not be sent, and then
  // gives up every frame in flight.
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override;
  std::size_t trackCount() const override { return live_; }
  const StageTimings& timings() const override { return timings_; }
  bool ready() override;
  std::optional<GroupSnapshot> stateBefore(std::int64_t frame) override;
  std::optional<std::int64_t> stateFrameAtMost(std::int64_t frame) override;
  // Sent with the next batch (GroupFrame.resume); false when the link reads no states (state
  // recovery off).
  bool resumeFrom(const GroupSnapshot& state) override;

 private:
  // Remembers which solver generation failed (ready() waits for a newer one) and throws.
  [[noreturn]] void fail(const std::string& reason);
  // A step failed: gives up the frames in flight, then fail().
  [[noreturn]] void failStep(const std::string& reason);

  GroupLink& link_;
  std::string stream_;
  std::uint32_t run_;
  std::chrono::milliseconds timeout_;
  std::deque<std::int64_t> in_flight_;  // submitted (sent or buffered), answer not yet awaited, in order
  msg::GroupFrame batch_;               // the buffered frames, not yet sent (stream, group, run set)
  std::optional<msg::GroupState> resume_;  // sent with the next frame submitted
  std::size_t batch_detections_ = 0;    // in batch_
  std::string send_failure_;            // not empty: a batch could not be sent (its frames are in in_flight_)
  std::int32_t generation_at_failure_ = 0;
  std::int32_t writer_generation_at_failure_ = 0;
  // The generations matched when the solver that answers now gave its first answer.
  bool answered_ = false;
  std::int32_t answered_generation_ = 0, answered_writer_generation_ = 0;
  std::optional<std::chrono::steady_clock::time_point> back_since_;  // when a new solver was first seen
  std::vector<TrackReport> reports_;  // the last valid answer
  std::size_t live_ = 0;
  StageTimings timings_;
};

}  // namespace cort::service
