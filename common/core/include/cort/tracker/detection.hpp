#pragma once
// What the detector gives the tracker for one frame.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "cort/geometry/box.hpp"

namespace cort {

// Index into ClassNames (cort/class_names.hpp). Classes are numbered by their position in the
// configuration's `classes` list, so ids are stable for a given configuration.
using ClassId = int;

struct Detection {
  ClassId class_id = 0;
  // Detector confidence, higher is better. Readers keep each format's own scale (MOT conf, KITTI
  // score column) except PointRCNN logits, which they map to (0, 1); the score thresholds in
  // the configuration are on this scale.
  float score = 1.0f;
  Box box;
};

// One appearance vector per detection, row i belonging to detection i. Row-major so that one
// embedding is contiguous in memory.
using EmbeddingMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Frame {
  std::int64_t number = 0;
  std::vector<Detection> detections;
  // Either empty (0 rows: the frame is tracked IoU-only, stage 2 is skipped) or exactly one row
  // per detection.
  EmbeddingMatrix embeddings;

  bool hasEmbeddings() const { return embeddings.rows() > 0; }
};

}  // namespace cort
