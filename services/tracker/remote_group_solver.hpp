#pragma once
// Remote class groups for cort-tracker --remote-groups: a cort::GroupSolver whose step() sends the
// group's detections to a cort-solver process (cort/group/<group>/frames) and waits, bounded, for
// its answer (cort/group/<group>/tracks).
//
// submit() sends the frame (the Tracker submits every group before stepping any, so the groups'
// round trips overlap); step() waits for the answer.
//
// Failover: when the answer does not come within the timeout, or the solver is known to be gone
// (its cort/solver_status writer lost liveliness, or no group-frames reader is matched), the frame
// is solved by a fresh local ClassSolver (from the factory), so no frame is ever missing. The
// group's tracks do NOT carry over: the fresh solver starts empty. Hand-back: once a new
// group-frames reader matches (a solver came back) and is alive, the group goes back to the remote
// solver from the next frame, again starting empty (once it has been matched both ways for
// kHandBackDelay, so that its answers reach us). Each switch reports the old backend's live
// tracks as Deleted and offsets the new backend's local ids past every id used so far, so the
// Tracker's global ids stay unique.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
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

#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"

namespace cort::service {

// Watches cort/solver_status: which groups have a live remote solver (AUTOMATIC liveliness, 0.5 s).
class SolverMonitor {
 public:
  explicit SolverMonitor(dds::Participant& participant);
  ~SolverMonitor();
  SolverMonitor(const SolverMonitor&) = delete;
  SolverMonitor& operator=(const SolverMonitor&) = delete;

  // True once a solver of `group` announced itself and every one of them then lost liveliness.
  bool lost(const std::string& group) const;

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
    mutable std::mutex mutex;
    std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::string> group_of;  // publication handle -> group
    std::map<std::string, std::set<eprosima::fastrtps::rtps::InstanceHandle_t>> alive;  // group -> live writers
  };
  dds::Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

// Failover counters and the log they go to, shared by every RemoteGroupSolver of a node (groups may
// be solved on different worker threads).
struct RemoteStats {
  std::ostream* log = nullptr;
  std::mutex log_mutex;
  std::atomic<std::uint64_t> failovers{0};
  std::atomic<std::uint64_t> handbacks{0};
  std::atomic<std::uint64_t> remote_frames{0};
  void print(const std::string& line);
};

// One remote group's DDS endpoints, shared by the RemoteGroupSolvers of every stream (streams are
// tracked one at a time, so at most one request per group is outstanding).
class GroupLink {
 public:
  GroupLink(dds::Participant& participant, const std::string& group, const SolverMonitor& monitor,
            dds::WaitMode wait_mode = dds::WaitMode::Block);
  const std::string& group() const { return group_; }
  // True once a solver is matched both ways (its frames reader and its tracks writer).
  bool waitForSolver(std::chrono::milliseconds timeout);
  // A solver is matched and not known to have lost liveliness.
  bool alive() const;
  // Counts group-frames readers ever matched: grows when a solver (re)appears.
  std::int32_t generation() const;
  // Counts group-tracks writers ever matched.
  std::int32_t writerGeneration() const;
  bool send(const msg::GroupFrame& message) { return frames_.write(message); }
  // The answer for (stream, frame), discarding any other (late) answer; nothing by `deadline`.
  std::optional<msg::GroupTracks> await(const std::string& stream, std::int64_t frame,
                                        std::chrono::steady_clock::time_point deadline);

 private:
  std::string group_;
  const SolverMonitor& monitor_;
  dds::Writer<msg::GroupFrame, msg::GroupFramePubSubType> frames_;
  dds::Reader<msg::GroupTracks, msg::GroupTracksPubSubType> tracks_;
};

class RemoteGroupSolver final : public GroupSolver {
 public:
  using LocalFactory = std::function<std::unique_ptr<GroupSolver>()>;
  RemoteGroupSolver(GroupLink& link, std::string stream, LocalFactory make_local, std::chrono::milliseconds timeout,
                    RemoteStats& stats);

  void submit(const Frame& frame, const std::vector<int>& detections) override;
  const std::vector<TrackReport>& step(const Frame& frame, const std::vector<int>& detections) override;
  std::size_t trackCount() const override;
  const StageTimings& timings() const override { return timings_; }
  bool remote() const { return !local_; }

 private:
  void failover(const Frame& frame, const std::string& reason);
  const std::vector<TrackReport>& solveLocally(const Frame& frame, const std::vector<int>& detections);
  // Report the current backend's live tracks as Deleted and move the id offset past every id used.
  void switchBackend();
  void emit(const std::vector<TrackReport>& reports);

  GroupLink& link_;
  std::string stream_;
  LocalFactory make_local_;
  std::chrono::milliseconds timeout_;
  RemoteStats& stats_;
  std::unique_ptr<GroupSolver> local_;  // set while failed over
  std::int32_t generation_at_failover_ = 0;
  std::int32_t writer_generation_at_failover_ = 0;
  std::optional<std::chrono::steady_clock::time_point> back_since_;  // when a new solver was first seen
  std::uint64_t id_offset_ = 0;
  std::uint64_t max_id_ = 0;
  std::size_t live_ = 0;
  std::vector<TrackReport> out_, retired_;
  // Set by submit() for the step() that follows: the frame it was for, and why it could not be
  // sent (empty: sent, or solved locally).
  std::optional<std::int64_t> submitted_frame_;
  std::string send_problem_;
  StageTimings timings_;
};

}  // namespace cort::service
