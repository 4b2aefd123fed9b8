#pragma once
// Readers and writers for MOTChallenge, KITTI tracking and PointRCNN detection files, and for
// CORT's embeddings CSV. Every reader throws ParseError naming the file and line of the first bad
// row: malformed numbers, wrong column counts, NaN or negative boxes (readKittiTracks keeps
// inverted ones, see there), box coordinates beyond ±1e9 (the tracker's rule,
// cort/geometry/box_check.hpp), unknown classes. Nothing is skipped silently; the only rows readers
// drop on purpose are documented below (KITTI DontCare). Blank lines, "\r\n" line endings and
// surrounding whitespace are accepted; there is no comment syntax.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "cort/tracker/class_names.hpp"
#include "cort/io/sequence.hpp"
#include "cort/tracker/track_report.hpp"

namespace cort::io {

// Readers pad a DetectionSequence to its last frame, so a corrupt frame number would allocate
// every frame before it; numbers that far beyond first_frame are rejected instead (10^7 frames
// is four days of 30 fps video), by the gt and result readers too.
inline constexpr std::int64_t kMaxFrames = 10'000'000;

// ---- MOTChallenge -----------------------------------------------------------------------------
// det.txt:     frame,id(-1),x,y,w,h,conf,x3d,y3d,z3d        (1-based frames; 7..10 columns)
// gt.txt:      frame,id,x,y,w,h,consider,class,visibility   (9 columns, MOT16+; 6..10 accepted)
// results:     frame,id,x,y,w,h,conf,-1,-1,-1
// MOT15 gt files have the det layout (10 columns, world coordinates in 8..10), so columns 8 and 9
// mean class and visibility only in rows of exactly 8 or 9 columns.

struct SeqInfo {
  std::string name;
  double frame_rate = 0.0;
  std::int64_t length = 0;
  int width = 0;
  int height = 0;
};
// seqinfo.ini: keys of the [Sequence] section, case-insensitive; seqLength is required, name,
// frameRate, imWidth and imHeight keep their defaults when absent. Other keys are ignored.
SeqInfo readSeqInfo(const std::string& path);

// Every detection gets `class_id` (MOT det files carry no class). `num_frames` > 0 pads the
// sequence to that length (from seqinfo.ini); a row beyond it is an error. Without it the
// sequence ends at the last frame with a row. The score is conf unchanged, not mapped into
// [0, 1]: public MOTChallenge detections use detector-specific scales (DPM scores are signed
// margins), so no single mapping is right and score thresholds must match the file's scale.
DetectionSequence readMotDetections(const std::string& path, ClassId class_id,
                                    std::int64_t num_frames = 0);
// gt or results, rows in file order. w and h must be finite and >= 0; columns 7.. are optional:
// score (col 7), class and visibility (cols 8, 9 of 8- or 9-column rows, see above).
std::vector<TrackedBox> readMotTracks(const std::string& path);
// frame,-1,x,y,w,h,score,-1,-1,-1 per detection, frames numbered as in the sequence (so a
// sequence read from KITTI, first frame 0, does not read back: MOT frames are 1-based). The class
// is not written.
void writeMotDetections(std::ostream& out, const DetectionSequence& sequence);
// The 9-column gt layout frame,id,x,y,w,h,score,class,visibility, so readMotTracks gets every
// MOT field back.
void writeMotTracks(std::ostream& out, const std::vector<TrackedBox>& rows);
// One line frame,id,x,y,w,h,score,-1,-1,-1 per report given; the caller decides which tracks to
// report (e.g. only Effective ones).
void writeMotResults(std::ostream& out, std::int64_t frame, const std::vector<TrackReport>& tracks);

// ---- KITTI tracking (label_02) ----------------------------------------------------------------
// frame id type truncated occluded alpha x1 y1 x2 y2 h w l x y z ry [score]   (0-based frames)

// Detections in label_02 layout (id is ignored, -1 by convention); the optional 18th column is
// the score (1 when absent), normally in [0, 1] but any finite value is accepted and kept, as
// tracker result files (CIWT: up to ~38) show other scales. Rows of type DontCare (any case) are
// skipped: they mark regions, not objects. Any other type must be in `classes`. x2 < x1 or
// y2 < y1 is an error.
DetectionSequence readKittiDetections(const std::string& path, const ClassNames& classes,
                                      std::int64_t num_frames = 0);
// label_02 gt or results, every row (DontCare included) in file order. truncated and occluded are
// converted like the KITTI devkit does, int(float(x)), since result files write "-1.000000".
// Coordinates must be finite, but inverted boxes (x2 < x1) are kept: real tracker output has
// them (CIWT 0006 writes x1 1251.1, x2 1242 after clipping only x2 to the image) and evaluators
// count such rows, so dropping or rejecting them would change the metrics.
std::vector<TrackedBox> readKittiTracks(const std::string& path);
// "frame -1 Type -1 -1 -10 x1 y1 x2 y2 -1 -1 -1 -1000 -1000 -1000 -10 score", Type being
// classes.name(class_id): readKittiDetections with the same classes reads it back.
void writeKittiDetections(std::ostream& out, const DetectionSequence& sequence,
                          const ClassNames& classes);
// All 18 columns; alpha and the 3D fields, which TrackedBox does not hold, are written as KITTI's
// "unknown" values. Throws std::invalid_argument for a type that is empty or contains whitespace
// (it would shift the columns).
void writeKittiTracks(std::ostream& out, const std::vector<TrackedBox>& rows);
// One results line per report given (the caller decides which tracks to report), in the
// writeKittiDetections layout with the track id in column 2.
void writeKittiResults(std::ostream& out, std::int64_t frame, const std::vector<TrackReport>& tracks,
                       const ClassNames& classes);

// ---- PointRCNN (KITTI dev-split public detections) --------------------------------------------
// <root>/<Class>/<seq>.txt, Class in {Pedestrian, Car, Cyclist}; rows
// frame,type,x1,y1,x2,y2,score,<3D fields>, type 1 = Pedestrian, 2 = Car, 3 = Cyclist; the 7 or
// 8 3D fields (h,w,l,x,y,z,ry[,alpha]; the dev-split files have 8) are checked to be numbers and
// ignored. A type not matching its folder is an error, as is a class missing from `classes`.
// The score is a logit; it is mapped to (0, 1) by the logistic function, which is monotonic, so
// thresholds keep their order: score = 1 / (1 + exp(-logit)).
float pointRcnnScore(double logit);
// Reads every class file that exists for `sequence` (at least one must). Detections within a
// frame are ordered Pedestrian, Car, Cyclist (the type id order), then by row.
DetectionSequence readPointRcnnSequence(const std::string& root, const std::string& sequence,
                                        const ClassNames& classes, std::int64_t num_frames = 0);
// Sequence names found under <root>/<Class>/, sorted.
std::vector<std::string> listPointRcnnSequences(const std::string& root);

// ---- Embeddings CSV ---------------------------------------------------------------------------
// frame,index,v0,v1,...,vD-1: one row per detection, `index` being its position in the frame's
// detection list. Every row must have the same D. A frame is either fully covered (every
// detection has a row) or absent (tracked IoU-only); a partly covered frame is an error.
// `frame` is Frame::number and must be in the sequence. Values must be finite floats. The whole
// file is validated before anything is stored: on error `sequence` is unchanged; on success every
// frame without rows is left with an empty matrix.
void readEmbeddings(const std::string& path, DetectionSequence& sequence);
// Rows for the frames that have embeddings, values printed with %.6g.
void writeEmbeddings(std::ostream& out, const DetectionSequence& sequence);

}  // namespace cort::io
