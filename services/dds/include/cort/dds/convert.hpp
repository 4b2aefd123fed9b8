#pragma once
// Conversions between cort_core's types and the DDS messages, and validation of incoming
// messages. Conversion is where untrusted bytes become tracker input, so every incoming message
// is checked here and errors name the topic, the frame and the field:
//   "cort/detections frame 12: detections[3].box.x1 is NaN"
// Class ids are not checked here: only the Tracker knows its configured classes and it rejects
// unknown ones itself.

#include <cstdint>
#include <string>
#include <vector>

#include "cort/tracker/detection.hpp"
#include "cort/tracker/tracker.hpp"
#include "cort.h"

namespace cort::dds {

// Limits on incoming messages, so a corrupt or hostile message cannot make us allocate without
// bound, track a frame for seconds or write a log line of megabytes. Keys have their own bounds
// (message_keys.hpp: stream names at most kMaxStreamName bytes, no control characters).
inline constexpr std::size_t kMaxDetections = 100000;
inline constexpr std::uint32_t kMaxEmbeddingDimension = 4096;
inline constexpr std::size_t kMaxTracks = 100000;
// Names: EmbeddingFrame.model, class names, group names, SolverStatus.group and host. At most
// this many bytes and no control characters (they are printed in log lines).
inline constexpr std::size_t kMaxName = 255;
// Class names in a table (DetectionFrame.class_names, TrackerConfiguration.class_names), and
// groups in a TrackerConfiguration.
inline constexpr std::size_t kMaxClassNames = 4096;

// Why `name` is not a name (at most kMaxName bytes, no control characters: bytes 0-31 and 127),
// e.g. "is 300 bytes, longer than the limit of 255"; "" when it is. Empty is for the caller to
// judge.
std::string nameProblem(const std::string& name);

// Where a sensor frame came from, carried beside the Frame (which knows only its number).
struct StreamInfo {
  std::string stream;
  std::int64_t stamp_ns = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

// Every to*Message below that takes a stream name throws std::invalid_argument when it is not
// one (checkStreamName: empty, longer than kMaxStreamName, a control character) rather than
// let the bounded key truncate it.

// --- cort::Frame <-> msg::DetectionFrame (+ msg::EmbeddingFrame) --------------------------------------
// Boxes travel as doubles, exactly as the tracker computes them.
msg::DetectionFrame toDetectionsMessage(const Frame& frame, const StreamInfo& info);
// Empty values (dimension 0) when the frame has no embeddings.
msg::EmbeddingFrame toEmbeddingsMessage(const Frame& frame, const std::string& stream, const std::string& model);
// Lazy re-ID's answer: only the rows `rows` (ascending, unique, < the detection count) of
// frame.embeddings, with detection_index = rows. Empty values when the frame has no embeddings.
msg::EmbeddingFrame toEmbeddingsMessage(const Frame& frame, const std::string& stream, const std::string& model,
                                        const std::vector<int>& rows);
// Lazy re-ID's request for the embeddings of `rows` (ascending) of frame `frame` of `stream`.
msg::EmbeddingRequest toEmbeddingRequest(const std::string& stream, std::int64_t frame, const std::vector<int>& rows);

// Throws std::invalid_argument (see the header comment) for a stream that is not a stream name,
// more than kMaxDetections detections, a class_names table of more than kMaxClassNames names or
// with a name that is not one (kMaxName), a box the core's rule refuses
// (cort/geometry/box_check.hpp: NaN, infinite, beyond ±kMaxBoxCoordinate or negative size:
// "detections[3].box.x1 is 1e+200, outside [-1e+09, 1e+09]") or a non-finite score.
void validate(const msg::DetectionFrame& message);
// What needs no detections: the stream, the model (kMaxName), the dimension (at most
// kMaxEmbeddingDimension), values a whole number of rows (at most kMaxDetections) of finite
// values; a non-empty detection_index ascending, unique, non-negative, with one row per index.
void validate(const msg::EmbeddingFrame& embeddings);
// Also checks that `embeddings` belongs to `detections` (stream and frame) and holds exactly
// count x dimension finite values, or, with a detection_index, one row per index, every index
// below the detection count.
void validate(const msg::EmbeddingFrame& embeddings, const msg::DetectionFrame& detections);
// The stream; detection_index at most kMaxDetections indices, ascending, unique, non-negative.
void validate(const msg::EmbeddingRequest& request);
// Also: every index below `detections` (the DetectionFrame's detection count).
void validate(const msg::EmbeddingRequest& request, std::size_t detections);

// Validates, then converts. `embeddings` may be null: the frame is then tracked IoU-only. With
// a detection_index, the listed rows are present and the others absent (Frame::embedded).
Frame toFrame(const msg::DetectionFrame& detections, const msg::EmbeddingFrame* embeddings = nullptr);

// --- cort::TrackReport / FrameResult <-> msg::Track / msg::TrackFrame ----------------------------
// `reported`: the output policy keeps the track in this frame's results (isReported).
msg::Track toTrackMessage(const TrackReport& report, bool reported);
// Throws std::invalid_argument for a state or stage outside the enums.
TrackReport toTrackReport(const msg::Track& message);

// Every track of `result` (alive and deleted; Track.state tells them apart), each marked
// Track.reported under `output`.
msg::TrackFrame toTracksMessage(const FrameResult& result, const std::string& stream, std::int64_t stamp_ns,
                                bool iou_only, const OutputParams& output);
// Throws std::invalid_argument for more than kMaxTracks tracks, non-finite boxes, or bad
// state/stage values. The per-stage counters of StageTimings are not on the wire and come back 0.
void validate(const msg::TrackFrame& message);
FrameResult toFrameResult(const msg::TrackFrame& message);

// --- one class group's traffic: msg::GroupFrame / msg::GroupTracks ---------------------------
// Both carry a batch of consecutive frames of one stream's run (GroupFrame.frames,
// GroupTracks.frames). A batch holds at most kMaxBatchFrames frames (the tracker's frames in
// flight per stream, GroupLink::kMaxInFlight) and, in all its frames, at most kMaxDetections
// detections (GroupFrame) or kMaxTracks tracks (GroupTracks): one sample is never larger than
// a frame may be times the batch limit.
inline constexpr std::size_t kMaxBatchFrames = 64;

// One frame of `group`'s batch: the detections at the (ascending) frame-level indices
// `detections`, those indices, and their embedding rows (none when the frame has none).
msg::GroupFrameEntry toGroupFrameEntry(const Frame& frame, const std::vector<int>& detections);
// A batch of one frame (toGroupFrameEntry) of `stream`'s `group`; run and fingerprint 0.
msg::GroupFrame toGroupFrameMessage(const Frame& frame, const std::vector<int>& detections, const std::string& stream,
                                    const std::string& group);
// Throws std::invalid_argument naming topic cort/group/<group>/frames (and the frame and field
// when one frame is at fault): a stream or group that is not one (kMaxName for groups), more
// than kMaxBatchFrames frames, frame numbers not ascending, more than kMaxDetections detections
// in all; in a frame: detection_index not the same size as detections or not ascending and
// >= 0, embeddings not count x dimension finite values, boxes the core's rule refuses (as for
// DetectionFrame), non-finite scores. An end_of_stream batch must hold no frame. A resume state
// must come with frames, be of the batch's stream, run, group and configuration, follow a frame
// before the first one, and pass validate(GroupState) (group_state.hpp).
void validate(const msg::GroupFrame& message);
// Converts one frame of a validated batch (validate(GroupFrame)) to a Frame holding just the
// group's detections (indices 0..n-1, the embeddings bit for bit); `detection_index`
// (optional) receives the frame-level indices.
Frame toGroupFrame(const msg::GroupFrameEntry& entry, std::vector<int>* detection_index = nullptr);

// The solver's answer to one frame: `reports` (local ids; detection_index already frame-level)
// and timings.
msg::GroupTracksEntry toGroupTracksEntry(const std::vector<TrackReport>& reports, const StageTimings& timings,
                                         std::int64_t frame);
// A batch of one answer (toGroupTracksEntry) of `stream`'s `group`; run 0.
msg::GroupTracks toGroupTracksMessage(const std::vector<TrackReport>& reports, const StageTimings& timings,
                                      const std::string& stream, const std::string& group, std::int64_t frame);
// The batch as a whole: throws std::invalid_argument naming topic cort/group/<group>/tracks and
// the field: a stream or group that is not one, more than kMaxBatchFrames frames, more than
// kMaxTracks tracks in all. The frames are checked one by one (validate(entry, group)).
void validateBatch(const msg::GroupTracks& message);
// One answer of `group`'s batch: throws std::invalid_argument naming topic
// cort/group/<group>/tracks, the frame and the field: more than kMaxTracks tracks, non-finite
// boxes, bad state/stage, detection_index < -1.
void validate(const msg::GroupTracksEntry& entry, const std::string& group);
// validateBatch and every frame.
void validate(const msg::GroupTracks& message);
// Validates the answer (validate(entry, group)), then converts. `timings` (optional) receives
// the stage times (counters come back 0).
std::vector<TrackReport> toGroupReports(const msg::GroupTracksEntry& entry, const std::string& group,
                                        StageTimings* timings = nullptr);

// --- cort/solver_status ----------------------------------------------------------------------
// Throws std::invalid_argument naming topic cort/solver_status and the field: a solver_id that is
// not a process key, a group or host that is not a name (kMaxName).
void validate(const msg::SolverStatus& message);

// --- cort/images -----------------------------------------------------------------------------
inline constexpr std::uint32_t kMaxImageSide = 8192;
inline constexpr std::size_t kMaxImageBytes = std::size_t{64} << 20;  // 64 MiB
// Throws std::invalid_argument naming topic cort/images, the frame and the field: a bad stream, a
// side of 0 or above kMaxImageSide, an encoding other than "bgr8" or "jpeg", bgr8 data that is
// not width x height x 3 bytes, jpeg data empty or above kMaxImageBytes.
void validate(const msg::Image& message);

}  // namespace cort::dds
