#pragma once
// What cort-tracker says and counts about remote groups: a cort::FailoverObserver per stream and
// remote group that prints each failover and hand-back on the node's log and adds to the node's
// counters (TrackerNodeSummary: failovers, handbacks, remote_frames).
//
//   cort-tracker: failover #N: group G, stream 'S', frame F: <reason>; solving it locally ...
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
  void print(const std::string& line);
};

class FailoverLog final : public FailoverObserver {
 public:
  FailoverLog(RemoteStats& stats, std::string group, std::string stream)
      : stats_(stats), group_(std::move(group)), stream_(std::move(stream)) {}
  void onFailover(std::int64_t frame, const std::string& reason) override;
  void onHandBack(std::int64_t frame) override;
  void onRemoteFrame(std::int64_t) override { ++stats_.remote_frames; }

 private:
  RemoteStats& stats_;
  std::string group_, stream_;
};

}  // namespace cort::service
