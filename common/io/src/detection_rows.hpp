#pragma once
// Internal to cort_io: one row of a detection file into its frame, shared by the whole-file readers
// (formats.hpp) and the streaming ones (detection_stream.hpp), so both check exactly the same
// things in the same order and give the same ParseError for a bad row.

#include "cort/tracker/class_names.hpp"
#include "text_fields.hpp"

namespace cort::io::rows {

// KITTI label_02 detection row (readKittiDetections): DontCare rows create their frame only.
void kittiDetection(const text::Row& row, const ClassNames& classes, text::FrameSink& sink);
// MOTChallenge det.txt row (readMotDetections), every detection of class `class_id`.
void motDetection(const text::Row& row, ClassId class_id, text::FrameSink& sink);

}  // namespace cort::io::rows
