#pragma once
// Bounds on one frame's work and memory (configuration section `limits`), so that no input,
// however large, makes the tracker allocate without bound: a frame over them is refused whole
// (FrameRefused, Reason::OverLimit) before any state changes.
//
// The cost matrices of a class group's sub-problem (stage 1, stage 2, recovery) are all at most
// tracks x detections of that group, and the assignment solver's own buffers are of that size or
// linear in it; the padded Hungarian builds the square max(tracks, detections)^2. `tracks` is the
// group's live tracks before the frame (a frame gap may delete some first: the check is on the
// upper bound, which is what a frame can be refused on before anything is stepped).

#include <cstddef>
#include <cstdint>
#include <string>

#include "cort/assignment/assignment_algorithm.hpp"

namespace cort {

struct FrameLimits {
  // Detections in one frame (every class, any score). Real sequences have tens to a few hundred.
  int max_detections = 4096;
  // Cells of one class group's cost matrix (costMatrixCells): 2048 x 2048, 32 MiB of doubles.
  int max_cost_cells = 4194304;
};

// The cells the assignment of a tracks x detections sub-problem holds: tracks x detections, or
// max(tracks, detections)^2 for the padded Hungarian. Saturates instead of overflowing.
std::uint64_t costMatrixCells(AssignmentKind algorithm, std::size_t tracks, std::size_t detections);

// Throws FrameRefused (OverLimit) naming frame `frame` when `detections` exceeds
// limits.max_detections: "frame 2: 100000 detections, more than limits.max_detections (4096)".
void checkDetectionCount(const FrameLimits& limits, std::int64_t frame, std::size_t detections);

// Throws FrameRefused (OverLimit) when class group `group`'s sub-problem exceeds
// limits.max_cost_cells: "frame 2, class group Car: 5000 tracks x 5000 detections = 25000000
// cost-matrix cells, more than limits.max_cost_cells (4194304)".
void checkCostCells(const FrameLimits& limits, AssignmentKind algorithm, std::int64_t frame, const std::string& group,
                    std::size_t tracks, std::size_t detections);

}  // namespace cort
