// What every DDS process uses to bound its streams and its log, without DDS: the rate-limited
// log (lines per kind bounded, the held-back ones tallied), the bounded set of refused names, and
// the --max-streams / --stream-timeout options (NaN, infinity and negative seconds refused).

#include <chrono>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include "cort/app/rate_limited_log.hpp"
#include "cort/app/stream_limits.hpp"

namespace cort::app {
namespace {

using namespace std::chrono_literals;
using Clock = RateLimitedLog::Clock;

std::size_t lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(RateLimitedLog, PrintsABurstThenOneLineAPeriodAndTalliesTheRest) {
  std::ostringstream out;
  RateLimitedLog log(out, "tool: ", 3, 1s);
  const Clock::time_point t0{};
  int built = 0;
  const auto line = [&] {
    ++built;
    return std::string("refused frame");
  };
  for (int i = 0; i < 100; ++i) log.print("refused", line, t0);
  EXPECT_EQ(lines(out.str()), 3u);
  EXPECT_EQ(built, 3) << "a line held back is never built";
  EXPECT_EQ(log.heldBack(), 97u);
  // Half a period later: still nothing; a period later one line, which says what it held back.
  EXPECT_FALSE(log.print("refused", line, t0 + 500ms));
  EXPECT_TRUE(log.print("refused", line, t0 + 1s));
  EXPECT_FALSE(log.print("refused", line, t0 + 1s + 1ms));
  EXPECT_NE(out.str().find("tool: refused frame (98 more like it not printed)\n"), std::string::npos) << out.str();
  EXPECT_EQ(log.heldBack(), 99u);
  // Another kind has its own budget.
  EXPECT_TRUE(log.print("duplicate", [] { return std::string("duplicate"); }, t0 + 1s + 2ms));
  // After a long quiet spell the budget is a burst again, not more.
  for (int i = 0; i < 10; ++i) log.print("refused", line, t0 + 1h);
  EXPECT_EQ(lines(out.str()), 3u + 1u + 1u + 3u);
}

TEST(RecentNames, RemembersTheLastNamesOnly) {
  RecentNames names(2);
  EXPECT_TRUE(names.insert("a"));
  EXPECT_FALSE(names.insert("a"));
  EXPECT_TRUE(names.insert("b"));
  EXPECT_TRUE(names.insert("c"));  // forgets a
  EXPECT_EQ(names.size(), 2u);
  EXPECT_FALSE(names.contains("a"));
  EXPECT_TRUE(names.contains("b"));
  names.erase("b");
  EXPECT_TRUE(names.insert("b"));
  EXPECT_TRUE(names.insert("a"));
}

int parse(StreamLimits& limits, std::vector<std::string> args) {
  CLI::App app{"test"};
  addStreamLimitOptions(app, limits, "its state is freed");
  args.insert(args.begin(), "test");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return 2;
  }
  return 0;
}

TEST(StreamLimitOptions, TakeCountsAndFiniteSecondsOnly) {
  StreamLimits limits;
  EXPECT_EQ(limits.max_streams, StreamLimits::kDefaultMaxStreams);
  EXPECT_EQ(parse(limits, {"--max-streams", "16", "--stream-timeout", "0.5"}), 0);
  EXPECT_EQ(limits.max_streams, 16u);
  EXPECT_DOUBLE_EQ(limits.idle_timeout_s, 0.5);
  EXPECT_TRUE(limits.expires());
  EXPECT_EQ(limits.idleTimeout(), std::chrono::duration_cast<Clock::duration>(500ms));
  EXPECT_EQ(parse(limits, {"--stream-timeout", "0"}), 0);
  EXPECT_FALSE(limits.expires());
  for (const char* bad : {"nan", "inf", "-1", "1e300", "x"}) {
    StreamLimits l;
    EXPECT_EQ(parse(l, {"--stream-timeout", bad}), 2) << bad;
  }
  for (const char* bad : {"0", "-3", "100001", "x"}) {
    StreamLimits l;
    EXPECT_EQ(parse(l, {"--max-streams", bad}), 2) << bad;
  }
}

}  // namespace
}  // namespace cort::app
