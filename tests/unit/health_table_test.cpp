// cort-status's table (tools/cort-status/health_table.hpp): what it accepts and refuses from a
// possibly hostile cort/health peer, how processes become gone or stopped, and its bound. Time
// is passed in, never read from the clock.

#include "cort-status/health_table.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace cort::status;
using namespace std::chrono_literals;

namespace {

HealthReport report(const std::string& program, int pid = 1, std::uint64_t frames = 0, std::int64_t stamp_ns = 1000) {
  HealthReport r;
  r.program = program;
  r.host = "host";
  r.process = "host:" + std::to_string(pid) + ":" + program;
  r.state = 1;
  r.stamp_ns = stamp_ns;
  r.uptime_s = 1.0;
  r.period_s = 1.0;
  r.frames = frames;
  r.latency_frames = 3;
  r.latency_p50_us = 10.0;
  r.latency_p99_us = 20.0;
  return r;
}

const Clock::time_point t0{std::chrono::seconds(1000)};

}  // namespace

TEST(HealthTable, AcceptsAValidReportAndCountsFramesPerSecondOnThePublishersStamps) {
  HealthTable table;
  EXPECT_EQ(table.accept(report("cort-tracker", 7, 100, 1'000'000'000), "w", t0), "");
  EXPECT_EQ(table.accept(report("cort-tracker", 7, 150, 1'500'000'000), "w", t0 + 2s), "");
  const auto rows = table.rows(t0 + 2s + 250ms);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].program, "cort-tracker");
  EXPECT_EQ(rows[0].state, ProcessState::Running);
  EXPECT_EQ(rows[0].frames, 150u);
  EXPECT_DOUBLE_EQ(rows[0].frames_per_s, 100.0);  // 50 frames in 0.5 s of its clock
  EXPECT_DOUBLE_EQ(rows[0].age_s, 0.25);
  EXPECT_EQ(table.refused(), 0u);
}

TEST(HealthTable, RefusesHostileFieldsAndCountsEachRefusal) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<HealthReport, std::string>> bad;
  auto add = [&](auto change, const std::string& field) {
    HealthReport r = report("cort-solver");
    change(r);
    bad.emplace_back(r, field);
  };
  add([](HealthReport& r) { r.process.clear(); }, "process");
  add([](HealthReport& r) { r.process = std::string(300, 'a') + ":cort-solver"; }, "process");
  add([](HealthReport& r) { r.process = "h\n:1:cort-solver"; }, "process");
  add([](HealthReport& r) { r.process = "h:1:cort-tracker"; }, "process");  // not its program's
  add([](HealthReport& r) { r.program = "cort solver"; r.process = "h:1:cort solver"; }, "program");
  add([](HealthReport& r) { r.program = std::string(65, 'p'); r.process = "h:1:" + r.program; }, "program");
  add([](HealthReport& r) { r.host = "a\x1b[2Jb"; }, "host");
  add([](HealthReport& r) { r.state = 7; }, "state");
  add([](HealthReport& r) { r.state = -1; }, "state");
  add([](HealthReport& r) { r.stamp_ns = -5; }, "stamp_ns");
  add([&](HealthReport& r) { r.uptime_s = nan; }, "uptime_s");
  add([](HealthReport& r) { r.uptime_s = -1.0; }, "uptime_s");
  add([](HealthReport& r) { r.period_s = 0.0; }, "period_s");
  add([&](HealthReport& r) { r.period_s = inf; }, "period_s");
  add([](HealthReport& r) { r.period_s = 4000.0; }, "period_s");
  add([&](HealthReport& r) { r.latency_p50_us = nan; }, "latency_p50_us");
  add([](HealthReport& r) { r.latency_p99_us = -3.0; }, "latency_p99_us");
  add([](HealthReport& r) { r.latency_p50_us = 30.0; }, "latency_p50_us");  // above p99
  HealthTable table;
  for (const auto& [r, field] : bad) {
    const std::string why = table.accept(r, "w", t0);
    EXPECT_EQ(why.rfind(field, 0), 0u) << "expected a refusal naming " << field << ", got '" << why << "'";
  }
  EXPECT_EQ(table.refused(), bad.size());
  EXPECT_TRUE(table.rows(t0).empty());
  EXPECT_FALSE(table.lastRefusal().empty());
  // Frames going back for the same writer.
  EXPECT_EQ(table.accept(report("cort-solver", 1, 10), "w", t0), "");
  EXPECT_NE(table.accept(report("cort-solver", 1, 9), "w", t0), "");
  EXPECT_EQ(table.rows(t0)[0].frames, 10u);
  // Refusals from the type (did not deserialize) count too.
  table.refuse(2, "does not deserialize");
  EXPECT_EQ(table.refused(), bad.size() + 1 + 2);
}

TEST(HealthTable, StoppedAfterSayingSoGoneWhenKilledSilentOrUnregisteredUnannounced) {
  HealthTable table;
  HealthReport stopping = report("cort-record", 1);
  stopping.state = 2;
  ASSERT_EQ(table.accept(stopping, "a", t0), "");
  ASSERT_EQ(table.accept(report("cort-tracker", 2), "b", t0), "");
  ASSERT_EQ(table.accept(report("cort-solver", 3), "c", t0), "");
  ASSERT_EQ(table.accept(report("cort-replay", 4), "d", t0), "");
  table.writerGone("a", /*unregistered=*/true, t0);
  table.writerGone("b", /*unregistered=*/true, t0);
  table.writerGone("c", /*unregistered=*/false, t0);  // liveliness lost
  auto state = [&](const std::string& program, Clock::time_point now) {
    for (const auto& r : table.rows(now))
      if (r.program == program) return r.state;
    return ProcessState::Starting;
  };
  EXPECT_EQ(state("cort-record", t0), ProcessState::Stopped);
  EXPECT_EQ(state("cort-tracker", t0), ProcessState::Gone);
  EXPECT_EQ(state("cort-solver", t0), ProcessState::Gone);
  EXPECT_EQ(state("cort-replay", t0 + 3s), ProcessState::Running);  // 3 periods: not yet
  EXPECT_EQ(state("cort-replay", t0 + 3001ms), ProcessState::Gone);  // samples stopped
  table.writerAlive("c");
  EXPECT_EQ(state("cort-solver", t0 + 1s), ProcessState::Running);  // it was only slow
  // Gone rows are forgotten kForgetAfterSeconds after they went: the unregistered and killed at
  // t0, the silent ones when their third period ran out (t0 + 3 s).
  EXPECT_EQ(table.rows(t0 + 61s).size(), 2u);
  EXPECT_EQ(table.rows(t0 + 64s).size(), 0u);
}

TEST(HealthTable, HoldsABoundedNumberOfProcessesEvictingOnlyGoneOnes) {
  HealthTable table(2);
  ASSERT_EQ(table.accept(report("cort-tracker", 1), "a", t0), "");
  ASSERT_EQ(table.accept(report("cort-solver", 2), "b", t0 + 1s), "");
  EXPECT_NE(table.accept(report("cort-record", 3), "c", t0 + 1s), "");  // both live: refused
  EXPECT_EQ(table.refused(), 1u);
  EXPECT_EQ(table.rows(t0 + 1s).size(), 2u);
  table.writerGone("a", false, t0 + 1s);
  EXPECT_EQ(table.accept(report("cort-record", 3), "c", t0 + 2s), "");  // replaces the gone one
  const auto rows = table.rows(t0 + 2s);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].program, "cort-record");
  EXPECT_EQ(rows[1].program, "cort-solver");
  // Many processes with invented ids never grow it.
  for (int pid = 10; pid < 1000; ++pid) (void)table.accept(report("cort-x", pid), "w" + std::to_string(pid), t0 + 2s);
  EXPECT_EQ(table.rows(t0 + 2s).size(), 2u);
}

TEST(HealthTable, PrintsATableAndJsonEvenForBytesThatAreNotUtf8) {
  HealthTable table;
  HealthReport r = report("cort-tracker", 9, 42);
  r.host = "\xff\xfe";
  ASSERT_EQ(table.accept(r, "w", t0), "");
  const auto rows = table.rows(t0);
  const std::string text = formatTable(rows, table);
  EXPECT_NE(text.find("PROGRAM"), std::string::npos);
  EXPECT_NE(text.find("host:9:cort-tracker"), std::string::npos) << text;
  EXPECT_NE(text.find("running"), std::string::npos) << text;
  const nlohmann::json j = toJson(rows, table);
  EXPECT_EQ(j["processes"][0]["frames"], 42);
  EXPECT_EQ(j["processes"][0]["state"], "running");
  EXPECT_NO_THROW((void)j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}
