#pragma once
// What cort-tracker says and counts about remote groups: a cort::FailoverObserver per stream and
// remote group that prints each failover and hand-back on the node's log and adds to the node's
// counters (TrackerNodeSummary: failovers, handbacks, remote_frames, state_recoveries,
// state_losses).
//
//   cort-tracker: failover #N: group G, stream 'S', frame F: <reason>; solving it locally ...
//                 [; K later frames in flight are solved here too, in order]
//   cort-tracker: hand-back #N: group G, stream 'S', frame F: a remote solver is back; ...
//
// With state recovery the failover line is followed by what became of the group's tracks:
//   cort-tracker: state recovered: group G, stream 'S', frame F: ... tracks and ids continue
//   cort-tracker: state recovered: group G, stream 'S', frame F: no live track to carry over
//   cort-tracker: state lost: group G, stream 'S', frame F: <why>; the group's tracks restart empty
// and the hand-back line says whether the tracks were carried to the solver.

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <mutex>
#include <string>
#include <utility>

#include "cort/tracker/failover_solver.hpp"

namespace cort::service {

// Shared by every FailoverLog of a node: streams and groups are solved on several threads.
struct RemoteStats {
  std::ostream* log = nullptr;  // nullptr: std::cerr
  std::mutex log_mutex;
  std::atomic<std::uint64_t> failovers{0};
  std::atomic<std::uint64_t> handbacks{0};
  std::atomic<std::uint64_t> remote_frames{0};
  // Failovers after which the group's tracks and ids went on: from the solver's state, or with
  // no live track to lose.
  std::atomic<std::uint64_t> state_recoveries{0};
  // Failovers with state recovery on that could not carry the tracks over (they restarted empty).
  std::atomic<std::uint64_t> state_losses{0};
  // The most frames in flight after a failed one at a failover (pipelining; solved locally).
  std::atomic<std::uint64_t> failover_in_flight{0};
  // The most frames of one stream in flight to its remote groups at once (TrackerNode).
  std::atomic<std::uint64_t> pipeline_peak{0};
  static void raise(std::atomic<std::uint64_t>& peak, std::uint64_t value);
  void print(const std::string& line);
};

class FailoverLog final : public FailoverObserver {
 public:
  FailoverLog(RemoteStats& stats, std::string group, std::string stream, Recovery recovery = Recovery::Off)
      : stats_(stats), group_(std::move(group)), stream_(std::move(stream)), recovery_(recovery) {}
  void onFailover(std::int64_t frame, const std::string& reason) override;
  void onFailoverInFlight(std::int64_t frame, std::size_t later) override;
  void onHandBack(std::int64_t frame) override;
  void onRemoteFrame(std::int64_t) override { ++stats_.remote_frames; }
  void onStateRecovered(std::int64_t frame, std::int64_t state_frame, std::size_t replayed) override;
  void onStateLost(std::int64_t frame, const std::string& reason) override;
  void onNothingToRecover(std::int64_t frame) override;
  void onStateHandedBack(std::int64_t frame, bool carried) override;

 private:
  std::string where(std::int64_t frame) const;  // "group G, stream 'S', frame F"
  void printHandBack(std::int64_t frame, bool carried);  // the hand-back line

  RemoteStats& stats_;
  std::string group_, stream_;
  Recovery recovery_;
  std::size_t later_ = 0;  // onFailoverInFlight's, for the next onFailover line
};

}  // namespace cort::service
