#pragma once
// What the cort_io tests share: a temporary folder, the ParseError assertion, detection and
// sequence comparisons, and the class tables the inline files use.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cort/tracker/class_names.hpp"
#include "cort/io/formats.hpp"
#include "cort/io/sequence.hpp"

namespace cort::io::testing {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir per test, removed afterwards. The name mixes a random
// number, the clock and a counter so parallel test processes never share one.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    std::random_device random;
    for (int attempt = 0; attempt < 100; ++attempt) {
      const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
      path_ = fs::temp_directory_path() / ("cort_io_test_" + std::to_string(random()) + "_" +
                                           std::to_string(stamp) + "_" + std::to_string(counter++));
      if (fs::create_directory(path_)) return;
    }
    throw std::runtime_error("cannot create a temporary directory");
  }
  ~TempDir() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path(const std::string& name) const { return (path_ / name).string(); }

  // Binary mode: the bytes, "\r\n" included, are exactly what the test wrote.
  std::string write(const std::string& name, const std::string& contents) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << contents;
    return file.string();
  }

 private:
  fs::path path_;
};

// Passes when `call` throws a ParseError that names `file`, points at `line` (":LINE:" in the
// message; 0 = the file as a whole) and contains `word`.
template <typename Call>
::testing::AssertionResult throwsParseError(Call&& call, const std::string& file, std::size_t line,
                                            const std::string& word) {
  try {
    call();
  } catch (const ParseError& error) {
    const std::string what = error.what();
    if (what.find(file) == std::string::npos) {
      return ::testing::AssertionFailure() << "message does not name " << file << ": " << what;
    }
    if (error.line() != line) {
      return ::testing::AssertionFailure()
             << "line " << error.line() << ", expected " << line << ": " << what;
    }
    const std::string located = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
    if (what.rfind(located, 0) != 0) {
      return ::testing::AssertionFailure()
             << "message does not start with '" << located << "': " << what;
    }
    if (what.find(word) == std::string::npos) {
      return ::testing::AssertionFailure() << "message lacks '" << word << "': " << what;
    }
    return ::testing::AssertionSuccess() << what;
  } catch (const std::exception& other) {
    return ::testing::AssertionFailure() << "threw something else: " << other.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

inline Detection makeDetection(ClassId class_id, float score, Box box) {
  Detection detection;
  detection.class_id = class_id;
  detection.score = score;
  detection.box = box;
  return detection;
}

inline void expectBoxNear(const Box& actual, const Box& expected, double tolerance) {
  EXPECT_NEAR(actual.x1, expected.x1, tolerance);
  EXPECT_NEAR(actual.y1, expected.y1, tolerance);
  EXPECT_NEAR(actual.x2, expected.x2, tolerance);
  EXPECT_NEAR(actual.y2, expected.y2, tolerance);
}

inline void expectSequencesNear(const DetectionSequence& actual, const DetectionSequence& expected,
                         double box_tolerance, double score_tolerance, bool compare_classes) {
  EXPECT_EQ(actual.first_frame, expected.first_frame);
  ASSERT_EQ(actual.frames.size(), expected.frames.size());
  for (std::size_t f = 0; f < expected.frames.size(); ++f) {
    SCOPED_TRACE("frame index " + std::to_string(f));
    EXPECT_EQ(actual.frames[f].number, expected.frames[f].number);
    ASSERT_EQ(actual.frames[f].detections.size(), expected.frames[f].detections.size());
    for (std::size_t d = 0; d < expected.frames[f].detections.size(); ++d) {
      const Detection& a = actual.frames[f].detections[d];
      const Detection& e = expected.frames[f].detections[d];
      expectBoxNear(a.box, e.box, box_tolerance);
      EXPECT_NEAR(a.score, e.score, score_tolerance);
      if (compare_classes) {
        EXPECT_EQ(a.class_id, e.class_id);
      }
    }
  }
}

inline const ClassNames& carPedestrian() {
  static const ClassNames classes({"Car", "Pedestrian"});
  return classes;
}

inline const ClassNames& pointRcnnClasses() {
  static const ClassNames classes({"Car", "Pedestrian", "Cyclist"});
  return classes;
}


}  // namespace cort::io::testing
