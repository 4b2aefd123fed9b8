#pragma once
// In-memory forms of the files the readers parse, and the error they throw.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cort/geometry/box.hpp"
#include "cort/tracker/detection.hpp"

namespace cort::io {

// Thrown for any malformed input. what() is "FILE:LINE: message" (LINE omitted when the problem
// is not on one line, e.g. a missing file), so a user can jump straight to the bad row.
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, std::size_t line, const std::string& message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }  // 1-based; 0 = the file as a whole

 private:
  std::string file_;
  std::size_t line_;
};

// A sequence of detection frames with consecutive numbers: frames[i].number == first_frame + i.
// Frames without detections are present (and empty) so the tracker still predicts through them.
struct DetectionSequence {
  std::string name;
  std::int64_t first_frame = 0;  // 0 for KITTI, 1 for MOTChallenge
  std::vector<Frame> frames;
};

// One row of a ground-truth or tracker-result file: a box with an identity.
struct TrackedBox {
  std::int64_t frame = 0;
  std::int64_t id = 0;
  std::string type;       // KITTI object type ("Car", "DontCare", ...); empty for MOT
  int mot_class = -1;     // MOT gt class column (1 = pedestrian, ...); -1 when absent
  Box box;
  double score = 1.0;     // MOT conf / "consider" flag; KITTI score column (1 when absent)
  double visibility = 1.0;  // MOT gt visibility ratio (1 when absent)
  int truncated = 0;      // KITTI truncation level (0..2; -1 in result files)
  int occluded = 0;       // KITTI occlusion level (0..3; -1 in result files)
};

}  // namespace cort::io
