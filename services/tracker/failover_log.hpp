#pragma once
// What cort-tracker says and counts about remote groups: a cort::FailoverObserver per stream and
// remote group that prints each failover and hand-back on the node's log and adds to the node's
// counters (TrackerNodeSummary: failovers, handbacks, remote_frames).
//
//   cort-tracker: failover #N: group G, stream 'S', frame F: <reason>; solving it locally ...
//                 [; K later frames in flight are solved here too, in order]
//   cort-tracker: hand-back #N: group G, stream 'S', frame F: a remote solver is back; ...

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
  // The most frames in flight after a failed one at a failover (pipelining; solved locally).
  std::atomic<std::uint64_t> failover_in_flight{0};
  // The most frames of one stream in flight to its remote groups at once (TrackerNode).
  std::atomic<std::uint64_t> pipeline_peak{0};
  static void raise(std::atomic<std::uint64_t>& peak, std::uint64_t value);
  void print(const std::string& line);
};

class FailoverLog final : public FailoverObserver {
 public:
  FailoverLog(RemoteStats& stats, std::string group, std::string stream)
      : stats_(stats), group_(std::move(group)), stream_(std::move(stream)) {}
  void onFailover(std::int64_t frame, const std::string& reason) override;
  void onFailoverInFlight(std::int64_t frame, std::size_t later) override;
  void onHandBack(std::int64_t frame) override;
  void onRemoteFrame(std::int64_t) override { ++stats_.remote_frames; }

 private:
  RemoteStats& stats_;
  std::string group_, stream_;
  std::size_t later_ = 0;  // onFailoverInFlight's, for the next onFailover line
};

}  // namespace cort::service
