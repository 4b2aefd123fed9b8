#include "cort/tracker/frame_limits.hpp"

#include <algorithm>
#include <limits>

#include "cort/tracker/frame_refused.hpp"

namespace cort {

namespace {

std::uint64_t saturatingProduct(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}

}  // namespace

std::uint64_t costMatrixCells(AssignmentKind algorithm, std::size_t tracks, std::size_t detections) {
  if (tracks == 0 || detections == 0) return 0;  // nothing to assign: no matrix is built
  if (algorithm == AssignmentKind::Hungarian) {
    const std::uint64_t n = std::max(tracks, detections);
    return saturatingProduct(n, n);
  }
  return saturatingProduct(tracks, detections);
}

void checkDetectionCount(const FrameLimits& limits, std::int64_t frame, std::size_t detections) {
  if (detections <= static_cast<std::size_t>(limits.max_detections)) return;
  throw FrameRefused(FrameRefused::Reason::OverLimit, frame,
                     "frame " + std::to_string(frame) + ": " + std::to_string(detections) +
                         " detections, more than limits.max_detections (" + std::to_string(limits.max_detections) +
                         ")");
}

void checkCostCells(const FrameLimits& limits, AssignmentKind algorithm, std::int64_t frame, const std::string& group,
                    std::size_t tracks, std::size_t detections) {
  const std::uint64_t cells = costMatrixCells(algorithm, tracks, detections);
  if (cells <= static_cast<std::uint64_t>(limits.max_cost_cells)) return;
  const std::string shape = algorithm == AssignmentKind::Hungarian ? " (padded to a square)" : "";
  throw FrameRefused(FrameRefused::Reason::OverLimit, frame,
                     "frame " + std::to_string(frame) + ", class group " + group + ": " + std::to_string(tracks) +
                         " tracks x " + std::to_string(detections) + " detections = " + std::to_string(cells) +
                         " cost-matrix cells" + shape + ", more than limits.max_cost_cells (" +
                         std::to_string(limits.max_cost_cells) + ")");
}

}  // namespace cort
