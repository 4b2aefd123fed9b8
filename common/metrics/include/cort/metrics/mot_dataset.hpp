#pragma once
// MOTChallenge 2D boxes as TrackEval's MotChallenge2DBox
// (trackeval/datasets/mot_challenge_2d_box.py) loads and preprocesses them, for its one class,
// pedestrian:
//
//  loading   gt and tracker rows frame,id,x,y,w,h,conf/consider,class,... (1-based frames; the
//            length comes from seqinfo.ini). Boxes are (x, y, x + w, y + h). No row is dropped
//            while loading; an id twice in a frame is an error (checked before and after
//            preprocessing, as TrackEval does). A tracker row with a class column (8 or 9
//            columns) above 1 is an error ("Evaluation is only valid for pedestrian class").
//  DO_PREPROC (default on; never for MOT15): tracker dets matched (Hungarian on IoU, pairs below
//            0.5 excluded) to a gt of a distractor class, person_on_vehicle 2, static_person 7,
//            distractor 8, reflection 12 (MOT20 adds non_mot_vehicle 6), are removed.
//  always    gt rows whose column 7 ("consider", zero_marked) truncates to 0 are removed, and,
//            except for MOT15, gt rows whose class is not 1 (pedestrian). So with
//            DO_PREPROC=False zero-marked and non-pedestrian gt still go; only the distractor
//            matching is skipped.
//
// MOT15 gt has no class column (its columns 8-10 are world coordinates, which cort_io reads as
// "no class"), so the benchmark is MOT15 when no gt row has one; MOTBenchmark::Auto picks it that
// way, otherwise it behaves as MOT17 (= MOT16). Rows beyond seqLength, which TrackEval drops
// without a word, are an error here.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cort/geometry/box.hpp"
#include "cort/metrics/eval_sequence.hpp"
#include "cort/metrics/evaluation.hpp"

namespace cort::metrics {

enum class MotBenchmark { Auto, MOT15, MOT16, MOT17, MOT20 };

std::string_view motBenchmarkName(MotBenchmark benchmark);  // "auto", "MOT15", ...
// auto, MOT15, MOT16, MOT17 or MOT20, any case.
std::optional<MotBenchmark> parseMotBenchmark(std::string_view name);

struct MotOptions {
  bool do_preproc = true;  // TrackEval's DO_PREPROC
  MotBenchmark benchmark = MotBenchmark::Auto;
};

struct MotSequenceFiles {
  std::string name;
  std::string gt_file;       // <gt>/<name>/gt/gt.txt
  std::string tracker_file;  // <tracker>/<name>.txt
  std::int64_t num_frames = 0;  // seqLength from <gt>/<name>/seqinfo.ini
};

// TrackEval seqmaps (<benchmark>-<split>.txt): a header row ("name"), then one sequence name
// per row in the first comma-separated column; empty rows are skipped.
std::vector<std::string> readMotSeqmap(const std::string& path);

struct MotObject {
  std::int64_t id = 0;
  int mot_class = -1;        // column 8 when the row has one, else -1
  bool zero_marked = false;  // gt: int(column 7) == 0
  Box box;                   // (x, y, x + w, y + h)
};

// MotChallenge2DBox._load_raw_file for the gt and the tracker file of one sequence.
struct MotRawSequence {
  std::string name;
  std::vector<std::vector<MotObject>> gt;       // per timestep (frame t + 1)
  std::vector<std::vector<MotObject>> tracker;  // per timestep
  bool gt_has_classes = false;                  // some gt row has a class column
};

// Throws io::ParseError ("FILE:LINE: message") for a missing file, a bad row, a frame outside
// 1..num_frames or a non-pedestrian tracker class, and EvalError for an id twice in a frame.
MotRawSequence loadMotSequence(const MotSequenceFiles& files);

// The benchmark `options` ask for, Auto resolved from the gt (MOT15 when it has no classes).
MotBenchmark resolveMotBenchmark(const MotRawSequence& raw, MotBenchmark requested);

// MotChallenge2DBox.get_preprocessed_seq_data (class pedestrian).
EvalSequence preprocessMot(const MotRawSequence& raw, const MotOptions& options);

// Loads, preprocesses and scores every sequence; one class, "pedestrian". Threads as for
// evaluateKitti.
EvaluationResults evaluateMot(const std::vector<MotSequenceFiles>& sequences, const MotOptions& options,
                              int threads = 0);

}  // namespace cort::metrics
