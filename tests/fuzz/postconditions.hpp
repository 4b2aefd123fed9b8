#pragma once
// What a reader promises about what it returns (cort/io/formats.hpp, cort/io/sequence.hpp),
// checked on every input it accepts: a reader that returns a broken value instead of throwing is
// a finding too, since the tracker or the metrics would be the first to trip over it.

#include <cmath>
#include <cstdint>
#include <vector>

#include "cort/io/formats.hpp"
#include "cort/io/sequence.hpp"
#include "cort/tracker/class_names.hpp"
#include "expect.hpp"

namespace cort::fuzz {

inline bool finiteBox(const Box& b) {
  return std::isfinite(b.x1) && std::isfinite(b.y1) && std::isfinite(b.x2) && std::isfinite(b.y2);
}

// Consecutive frame numbers from first_frame, finite non-inverted boxes, finite scores, class ids
// of `classes`, and embeddings either absent or one row per detection.
inline void checkSequence(const io::DetectionSequence& sequence, const ClassNames& classes) {
  expect(static_cast<std::int64_t>(sequence.frames.size()) <= io::kMaxFrames, "at most kMaxFrames frames");
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) {
    const Frame& frame = sequence.frames[i];
    expect(frame.number == sequence.first_frame + static_cast<std::int64_t>(i), "consecutive frame numbers");
    expect(frame.embeddings.rows() == 0 ||
               frame.embeddings.rows() == static_cast<Eigen::Index>(frame.detections.size()),
           "embeddings absent or one row per detection");
    for (const Detection& d : frame.detections) {
      expect(finiteBox(d.box), "detection box finite");
      expect(d.box.x2 >= d.box.x1 && d.box.y2 >= d.box.y1, "detection box not inverted");
      expect(std::isfinite(d.score), "detection score finite");
      expect(d.class_id >= 0 && static_cast<std::size_t>(d.class_id) < classes.size(), "class id configured");
    }
    for (Eigen::Index r = 0; r < frame.embeddings.rows(); ++r)
      for (Eigen::Index c = 0; c < frame.embeddings.cols(); ++c)
        expect(std::isfinite(frame.embeddings(r, c)), "embedding values finite");
  }
}

// Rows of a gt or result file: the first kMaxFrames frames from `first_frame`, finite coordinates and scores
// (inverted boxes are allowed in KITTI files, see readKittiTracks).
inline void checkTrackedBoxes(const std::vector<io::TrackedBox>& rows, std::int64_t first_frame, bool allow_inverted) {
  for (const io::TrackedBox& row : rows) {
    expect(row.frame >= first_frame && row.frame - first_frame < io::kMaxFrames, "row frame in the first kMaxFrames");
    expect(finiteBox(row.box), "row box finite");
    expect(allow_inverted || (row.box.x2 >= row.box.x1 && row.box.y2 >= row.box.y1), "row box not inverted");
    expect(std::isfinite(row.score) && std::isfinite(row.visibility), "row score and visibility finite");
  }
}

}  // namespace cort::fuzz
