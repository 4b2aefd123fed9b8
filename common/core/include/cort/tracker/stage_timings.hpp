#pragma once
// Where one solver's frame time went, and what it matched: what a GroupSolver reports next to its
// tracks, summed over the groups in a FrameResult.

namespace cort {

struct StageTimings {
  double predict_us = 0.0;    // microseconds; includes predicting across a frame gap
  double stage1_us = 0.0;     // CIoU costs + assignment
  double stage2_us = 0.0;     // appearance costs + assignment (0 when skipped)
  double lifecycle_us = 0.0;  // updates, misses, deletions, births, reports
  int tracks = 0;             // tracks entering the frame
  int detections = 0;
  int stage1_matches = 0;
  int stage2_matches = 0;
  int recovery_matches = 0;

  double total_us() const { return predict_us + stage1_us + stage2_us + lifecycle_us; }
  StageTimings& operator+=(const StageTimings& o) {
    predict_us += o.predict_us;
    stage1_us += o.stage1_us;
    stage2_us += o.stage2_us;
    lifecycle_us += o.lifecycle_us;
    tracks += o.tracks;
    detections += o.detections;
    stage1_matches += o.stage1_matches;
    stage2_matches += o.stage2_matches;
    recovery_matches += o.recovery_matches;
    return *this;
  }
};

}  // namespace cort
