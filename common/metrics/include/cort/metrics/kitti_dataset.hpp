#pragma once
// KITTI tracking 2D boxes as TrackEval's Kitti2DBox (trackeval/datasets/kitti_2d_box.py) loads
// and preprocesses them, per class (car, pedestrian):
//
//  loading   gt and tracker label_02 rows; gt "DontCare" rows become crowd-ignore regions (ids
//            ignored); other rows with a negative id are dropped; types map case-insensitively
//            through TrackEval's table car 1, van 2, truck 3, pedestrian 4, person 5 (people
//            sitting; KITTI tracking writes "Person"), cyclist 6, tram 7, misc 8, dontcare 9,
//            car_2 1, and any other type is an error. Frames are 0-based; the sequence length
//            comes from the seqmap (its 4th column).
//  per class gt of the class and of its distractor class (car: van; pedestrian: person) and
//            tracker dets of the class are kept. Tracker dets are matched to those gt (Hungarian
//            on IoU, pairs below 0.5 excluded); a tracker det matched to a distractor gt, or to a
//            gt with occlusion > 2 or truncation > 0, is removed. Of the unmatched tracker dets,
//            those with height (y1 - y0) <= 25 px, and those whose area lies more than 50%
//            inside a DontCare region (intersection over the det's own area), are removed.
//            Finally only gt of the class with occlusion <= 2 and truncation <= 0 remain (gt
//            boxes are not filtered by height).
//
// TrackEval's valid_filter (classes to read) has no effect there (its `continue` only leaves
// the inner loop), so every known type is read, which is why an unknown type fails. Rows beyond
// the seqmap's length, which TrackEval drops without a word, are an error here.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cort/geometry/box.hpp"
#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/evaluation.hpp"

namespace cort::metrics {

enum class KittiClass { Car, Pedestrian };

std::string_view kittiClassName(KittiClass cls);  // "car", "pedestrian"
// "car" or "pedestrian", any case.
std::optional<KittiClass> parseKittiClass(std::string_view name);

struct SeqmapEntry {
  std::string name;
  std::int64_t num_frames = 0;
};

// evaluate_tracking.seqmap.<split>: rows "name empty start end" (spaces or commas); like
// TrackEval, the number of timesteps is int(4th column). Blank lines are skipped; a row with
// fewer than 4 fields, a non-integer or negative length, or a repeated name throws
// io::ParseError naming the file and line.
std::vector<SeqmapEntry> readKittiSeqmap(const std::string& path);

struct KittiSequenceFiles {
  std::string name;
  std::string gt_file;       // label_02/<name>.txt
  std::string tracker_file;  // <tracker>/<name>.txt
  std::int64_t num_frames = 0;
};

// One label_02 row after loading.
struct KittiObject {
  std::int64_t id = 0;
  int class_id = 0;     // TrackEval's class id (table above)
  Box box;              // x0 y0 x1 y1, possibly inverted as written
  int truncation = 0;   // int(float(column 4)); gt only
  int occlusion = 0;    // int(float(column 5)); gt only
};

// Kitti2DBox._load_raw_file for the gt and the tracker file of one sequence.
struct KittiRawSequence {
  std::string name;
  std::vector<std::vector<KittiObject>> gt;            // per timestep; DontCare excluded
  std::vector<std::vector<Box>> crowd_ignore_regions;  // gt DontCare boxes per timestep
  std::vector<std::vector<KittiObject>> tracker;       // per timestep
};

// Throws io::ParseError ("FILE:LINE: message") for a missing file, a bad row, an unknown type
// or a frame outside 0..num_frames-1.
KittiRawSequence loadKittiSequence(const KittiSequenceFiles& files);

// Kitti2DBox.get_preprocessed_seq_data for one class. Throws EvalError when an id occurs twice
// in a frame after preprocessing (TrackEval's _check_unique_ids).
EvalSequence preprocessKitti(const KittiRawSequence& raw, KittiClass cls);

// Loads every sequence once, preprocesses it per class and runs every metric; classes are named
// kittiClassName(cls), in the order given. Sequences are scored on `threads` threads (<= 0: one
// per core); the results do not depend on that number. Throws what loading and preprocessing
// throw, for the first failing sequence in the order given.
EvaluationResults evaluateKitti(const std::vector<KittiSequenceFiles>& sequences,
                                const std::vector<KittiClass>& classes, int threads = 0);

}  // namespace cort::metrics
