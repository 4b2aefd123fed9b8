#pragma once
// Exact comparison of tracker output for the unit tests: every field of every report, boxes
// bitwise (the same arithmetic in the same order gives the same doubles).

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cort/tracker/track_report.hpp"

namespace cort::testing {

inline void expectSameReport(const TrackReport& a, const TrackReport& b, const std::string& where) {
  EXPECT_EQ(a.id, b.id) << where;
  EXPECT_EQ(a.class_id, b.class_id) << where;
  EXPECT_EQ(a.box, b.box) << where;
  EXPECT_EQ(a.vx, b.vx) << where;
  EXPECT_EQ(a.vy, b.vy) << where;
  EXPECT_EQ(a.state, b.state) << where;
  EXPECT_EQ(a.age, b.age) << where;
  EXPECT_EQ(a.hits, b.hits) << where;
  EXPECT_EQ(a.misses, b.misses) << where;
  EXPECT_EQ(a.detection_index, b.detection_index) << where;
  EXPECT_EQ(a.stage, b.stage) << where;
  EXPECT_EQ(a.score, b.score) << where;
}

inline void expectSameReports(const std::vector<TrackReport>& a, const std::vector<TrackReport>& b,
                              const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (std::size_t i = 0; i < a.size(); ++i) expectSameReport(a[i], b[i], where + ", report " + std::to_string(i));
}

// One run's reports, frame by frame.
using RunReports = std::vector<std::vector<TrackReport>>;

inline void expectSameRuns(const RunReports& a, const RunReports& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t f = 0; f < a.size(); ++f) {
    expectSameReports(a[f], b[f], "frame " + std::to_string(f));
    if (::testing::Test::HasFailure()) return;
  }
}

}  // namespace cort::testing
