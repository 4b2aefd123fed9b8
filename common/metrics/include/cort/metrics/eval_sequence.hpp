#pragma once
// One sequence of one class, preprocessed and ready for the metrics: what TrackEval's
// get_preprocessed_seq_data returns (the `data` dict every metric's eval_sequence reads).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cort::metrics {

// Thrown for data TrackEval refuses to evaluate (an id twice in one frame, a frame outside the
// sequence, an unknown class); what() says which sequence, frame and ids.
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One timestep. Ids are contiguous: 0..num_gt_ids-1 and 0..num_tracker_ids-1 over the sequence.
struct EvalFrame {
  std::vector<int> gt_ids;
  std::vector<int> tracker_ids;
  // similarity(i, j) between gt_ids[i] and tracker_ids[j] (IoU for boxes), in [0, 1].
  Eigen::MatrixXd similarity;
};

struct EvalSequence {
  std::string name;
  std::vector<EvalFrame> frames;  // one per timestep, empty frames included (num_timesteps)
  int num_gt_ids = 0;
  int num_tracker_ids = 0;
  std::int64_t num_gt_dets = 0;
  std::int64_t num_tracker_dets = 0;

  std::int64_t numTimesteps() const { return static_cast<std::int64_t>(frames.size()); }
};

// A frame as the preprocessing leaves it, ids still as written in the files.
struct FileIdFrame {
  std::vector<std::int64_t> gt_ids;
  std::vector<std::int64_t> tracker_ids;
  Eigen::MatrixXd similarity;  // gt_ids.size() x tracker_ids.size()
};

// Mirrors the end of TrackEval's get_preprocessed_seq_data: checks that no id occurs twice in a
// frame (_check_unique_ids, which throws), relabels the ids in increasing order of their file
// value to 0..n-1 (the "Re-label IDs such that there are no empty IDs" step, np.unique order) and
// records the counts. `first_frame_number` is only for messages: the file's number of frames[0].
EvalSequence relabelIds(std::string name, std::vector<FileIdFrame> frames,
                        std::int64_t first_frame_number);

// _check_unique_ids on one frame's ids; `what` is "Tracker" or "Ground-truth".
void checkUniqueIds(const std::vector<std::int64_t>& ids, const std::string& sequence,
                    std::int64_t frame_number, const char* what);

}  // namespace cort::metrics
