// Time and runs in the service, without DDS: the tracking clock a stream's Tracker is stepped on
// (frame numbers, or stamps with a frame rate) and the run numbers remembered for ended streams.
// The StreamJoiner ending a stream's run is in stream_joiner_test.cpp.

#include <cstdint>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "cort/app/stream_runs.hpp"
#include "tracker/tracking_clock.hpp"

namespace cort::service {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kMs = 1000000;  // ns

TEST(TrackingClock, FollowsTheFrameNumbersWithoutAFrameRate) {
  TrackingClock clock;
  EXPECT_EQ(clock.advance(5, 0, 0.0f), 5);  // starts at the run's first number
  EXPECT_EQ(clock.advance(6, 100 * kMs, 0.0f), 6);
  EXPECT_EQ(clock.advance(9, 50 * kMs, 0.0f), 9);  // stamps are not looked at
  EXPECT_EQ(clock.advance(20, 0, 0.0f), 20);      // a gap of 11: 10 frames predicted across
  EXPECT_EQ(clock.lastNumber(), 20);
}

TEST(TrackingClock, CountsTheFramesBetweenStampsWithAFrameRate) {
  TrackingClock clock;
  EXPECT_EQ(clock.advance(0, 1000 * kMs, 10.0f), 0);
  EXPECT_EQ(clock.advance(1, 1100 * kMs, 10.0f), 1);   // 0.1 s at 10 Hz: one frame
  EXPECT_EQ(clock.advance(2, 2200 * kMs, 10.0f), 12);  // 1.1 s: 11 frames, whatever the numbers say
  EXPECT_EQ(clock.advance(3, 2240 * kMs, 10.0f), 13);  // 0.04 s rounds to 0: still one frame
  EXPECT_EQ(clock.advance(4, 2390 * kMs, 10.0f), 15);  // 0.15 s rounds to 2
  // A stamp that does not increase: the numbers count again.
  EXPECT_EQ(clock.advance(7, 2390 * kMs, 10.0f), 18);
  EXPECT_EQ(clock.advance(8, 2000 * kMs, 10.0f), 19);
  // No frame rate (0, negative, NaN): the numbers.
  EXPECT_EQ(clock.advance(10, 9000 * kMs, 0.0f), 21);
  EXPECT_EQ(clock.advance(11, 9900 * kMs, -5.0f), 22);
  EXPECT_EQ(clock.advance(12, 19900 * kMs, std::numeric_limits<float>::quiet_NaN()), 23);
}

TEST(TrackingClock, AbsurdJumpsAreBoundedAndNeverOverflow) {
  constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(TrackingClock::steps(0, std::numeric_limits<std::int64_t>::min(), 1, kMax, 1e30f), TrackingClock::kMaxStep);
  EXPECT_EQ(TrackingClock::steps(std::numeric_limits<std::int64_t>::min(), 0, kMax, 0, 0.0f), TrackingClock::kMaxStep);
  // An infinite frame rate is no frame rate: the numbers count.
  EXPECT_EQ(TrackingClock::steps(0, 0, 1, kMax, std::numeric_limits<float>::infinity()), 1);
  TrackingClock clock;
  clock.advance(kMax - 10, 0, 0.0f);
  EXPECT_EQ(clock.advance(kMax, 0, 0.0f), kMax);
  EXPECT_EQ(clock.advance(kMax, 0, 0.0f), kMax);  // saturated (restarts() says so first)
}

TEST(TrackingClock, AFrameNumberThatDoesNotIncreaseRestarts) {
  TrackingClock clock;
  EXPECT_FALSE(clock.restarts(0));  // nothing to restart yet
  clock.advance(10, 0, 0.0f);
  EXPECT_TRUE(clock.restarts(10));  // repeated
  EXPECT_TRUE(clock.restarts(3));   // back
  EXPECT_FALSE(clock.restarts(11));
}

TEST(StreamRuns, NumbersTheRunsOfAStreamThatComesBack) {
  app::StreamRuns runs(2);
  EXPECT_EQ(runs.start("cam0"), 0u);
  runs.ended("cam0", 1);
  EXPECT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs.start("cam0"), 1u);
  EXPECT_EQ(runs.size(), 0u);  // running again: its owner holds the run
  runs.ended("cam0", 2);
  EXPECT_EQ(runs.start("cam0"), 2u);
}

TEST(StreamRuns, RemembersABoundedNumberOfEndedStreams) {
  app::StreamRuns runs(2);
  runs.ended("a", 3);
  runs.ended("b", 4);
  runs.ended("c", 5);  // "a" ended longest ago: forgotten
  EXPECT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs.start("a"), 0u);
  EXPECT_EQ(runs.start("b"), 4u);
  EXPECT_EQ(runs.start("c"), 5u);
}

}  // namespace
}  // namespace cort::service
