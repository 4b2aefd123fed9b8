#include "cort/metrics/eval_sequence.hpp"

#include <algorithm>
#include <utility>

namespace cort::metrics {

void checkUniqueIds(const std::vector<std::int64_t>& ids, const std::string& sequence,
                    std::int64_t frame_number, const char* what) {
  if (ids.size() < 2) return;
  std::vector<std::int64_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::int64_t> duplicates;
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i] == sorted[i - 1] && (duplicates.empty() || duplicates.back() != sorted[i])) {
      duplicates.push_back(sorted[i]);
    }
  }
  if (duplicates.empty()) return;
  std::string message = std::string(what) +
                        (std::string(what) == "Tracker" ? " predicts" : " has") +
                        " the same ID more than once in a single timestep (sequence " + sequence +
                        ", frame " + std::to_string(frame_number) + ", ids:";
  for (const std::int64_t id : duplicates) message += " " + std::to_string(id);
  throw EvalError(message + ")");
}

namespace {

// np.unique over every frame, then the position of each file id in that sorted list.
std::vector<std::int64_t> sortedUniqueIds(const std::vector<FileIdFrame>& frames, bool gt) {
  std::vector<std::int64_t> all;
  for (const FileIdFrame& f : frames) {
    const auto& ids = gt ? f.gt_ids : f.tracker_ids;
    all.insert(all.end(), ids.begin(), ids.end());
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

std::vector<int> contiguousIds(const std::vector<std::int64_t>& file_ids,
                               const std::vector<std::int64_t>& unique_ids) {
  std::vector<int> out;
  out.reserve(file_ids.size());
  for (const std::int64_t id : file_ids) {
    const auto it = std::lower_bound(unique_ids.begin(), unique_ids.end(), id);
    out.push_back(static_cast<int>(it - unique_ids.begin()));
  }
  return out;
}

}  // namespace

EvalSequence relabelIds(std::string name, std::vector<FileIdFrame> frames,
                        std::int64_t first_frame_number) {
  EvalSequence seq;
  seq.name = std::move(name);
  for (std::size_t t = 0; t < frames.size(); ++t) {
    const std::int64_t frame_number = first_frame_number + static_cast<std::int64_t>(t);
    checkUniqueIds(frames[t].tracker_ids, seq.name, frame_number, "Tracker");
    checkUniqueIds(frames[t].gt_ids, seq.name, frame_number, "Ground-truth");
    if (frames[t].similarity.rows() != static_cast<Eigen::Index>(frames[t].gt_ids.size()) ||
        frames[t].similarity.cols() != static_cast<Eigen::Index>(frames[t].tracker_ids.size())) {
      throw std::invalid_argument("relabelIds: similarity matrix of frame " +
                                  std::to_string(frame_number) + " does not match its ids");
    }
  }
  const std::vector<std::int64_t> gt_unique = sortedUniqueIds(frames, true);
  const std::vector<std::int64_t> tracker_unique = sortedUniqueIds(frames, false);
  seq.num_gt_ids = static_cast<int>(gt_unique.size());
  seq.num_tracker_ids = static_cast<int>(tracker_unique.size());
  seq.frames.resize(frames.size());
  for (std::size_t t = 0; t < frames.size(); ++t) {
    EvalFrame& out = seq.frames[t];
    out.gt_ids = contiguousIds(frames[t].gt_ids, gt_unique);
    out.tracker_ids = contiguousIds(frames[t].tracker_ids, tracker_unique);
    out.similarity = std::move(frames[t].similarity);
    seq.num_gt_dets += static_cast<std::int64_t>(out.gt_ids.size());
    seq.num_tracker_dets += static_cast<std::int64_t>(out.tracker_ids.size());
  }
  return seq;
}

}  // namespace cort::metrics
