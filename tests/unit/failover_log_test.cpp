// cort-tracker's failover log: the lines operators (and the pipeline tests) look for, and the
// counters in the node's summary, shared by the logs of several streams and groups.

#include "tracker/failover_log.hpp"

#include <sstream>

#include <gtest/gtest.h>

namespace cort::service {
namespace {

TEST(FailoverLog, PrintsAndCountsEachSwitch) {
  std::ostringstream out;
  RemoteStats stats;
  stats.log = &out;
  FailoverLog cam0(stats, "Car", "cam0"), cam1(stats, "Pedestrian", "cam1");
  cam0.onRemoteFrame(0);
  cam0.onFailover(1, "no answer within 500 ms");
  cam1.onFailover(2, "the remote solver is gone (liveliness lost or unmatched)");
  cam0.onHandBack(9);
  cam1.onRemoteFrame(3);
  EXPECT_EQ(out.str(),
            "cort-tracker: failover #1: group Car, stream 'cam0', frame 1: no answer within 500 ms; solving it "
            "locally from this frame (the group's tracks restart empty)\n"
            "cort-tracker: failover #2: group Pedestrian, stream 'cam1', frame 2: the remote solver is gone "
            "(liveliness lost or unmatched); solving it locally from this frame (the group's tracks restart empty)\n"
            "cort-tracker: hand-back #1: group Car, stream 'cam0', frame 9: a remote solver is back; it solves the "
            "group from this frame (tracks restart empty)\n");
  EXPECT_EQ(stats.failovers.load(), 2u);
  EXPECT_EQ(stats.handbacks.load(), 1u);
  EXPECT_EQ(stats.remote_frames.load(), 2u);
}

}  // namespace
}  // namespace cort::service
