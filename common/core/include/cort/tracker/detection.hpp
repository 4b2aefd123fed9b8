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
  // Which rows of `embeddings` hold their detection's embedding: empty means every row does;
  // otherwise one entry per detection, 0 for an absent row. Lazy re-ID (Tracker::prepare) fills
  // only the rows it asked for: an absent row is never read (it may hold anything), stage 2 and
  // births skip its detection, and a track matched to it keeps its appearance history unchanged.
  std::vector<char> embedded;

  bool hasEmbeddings() const { return embeddings.rows() > 0; }
  // Whether detection i's embedding is there (i < detections.size(), the mask validated).
  bool hasEmbedding(std::size_t i) const { return hasEmbeddings() && (embedded.empty() || embedded[i] != 0); }
};

}  // namespace cort
