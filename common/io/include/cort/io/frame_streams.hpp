#pragma once
// Frame-by-frame readers: a detection file (KITTI label_02 or MOTChallenge det.txt) and its
// embeddings CSV, read a block at a time, so memory does not grow with the sequence. Each row is
// checked exactly as the whole-file readers of formats.hpp check it (the same ParseError, the
// same FILE:LINE), and the frames are those readKittiDetections / readMotDetections (then
// readEmbeddings) give, in number order.
//
// Streaming needs the rows sorted by frame (non-decreasing frame numbers; any order within a
// frame), which every detector and cort-synth writes. The whole-file readers accept any order;
// a stream throws UnsortedInput at the first row that goes back, and the caller falls back to
// reading the whole file (cort/app/sequence_stream.hpp does).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "cort/io/sequence.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/detection.hpp"

namespace cort::io {

// A row whose frame comes before a frame already read (detections) or already passed
// (embeddings): the file is not sorted by frame, so it cannot be streamed.
class UnsortedInput : public ParseError {
 public:
  using ParseError::ParseError;
};

class FrameStream {
 public:
  // As readKittiDetections(path, classes, num_frames).
  static FrameStream kitti(const std::string& path, const ClassNames& classes, std::int64_t num_frames = 0);
  // As readMotDetections(path, class_id, num_frames).
  static FrameStream mot(const std::string& path, ClassId class_id, std::int64_t num_frames = 0);

  FrameStream(FrameStream&&) noexcept;
  FrameStream& operator=(FrameStream&&) noexcept;
  ~FrameStream();

  // The next frame (numbers consecutive from firstFrame(), empty frames included, up to the last
  // row's frame or num_frames), or false after the last. Throws ParseError for a bad row and
  // UnsortedInput for a row out of frame order.
  bool next(Frame& frame);
  std::int64_t firstFrame() const;

 private:
  struct State;
  explicit FrameStream(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// The embeddings CSV of a sequence whose frames are first_frame .. first_frame + frame_count - 1,
// attached frame by frame in that order, with readEmbeddings' rules and messages.
class EmbeddingStream {
 public:
  // `deferred_coverage`: a partly covered frame is reported by finish(), after every row was
  // read, as readEmbeddings reports it (a bad row later in the file wins); otherwise at once.
  EmbeddingStream(const std::string& path, std::int64_t first_frame, std::int64_t frame_count,
                  bool deferred_coverage = false);
  EmbeddingStream(EmbeddingStream&&) noexcept;
  EmbeddingStream& operator=(EmbeddingStream&&) noexcept;
  ~EmbeddingStream();

  // Sets frame.embeddings from the frame's rows (empty when it has none). Frames must come in
  // number order, each once.
  void attach(Frame& frame);
  // The rest of the file (rows beyond the last frame are errors); throws a deferred error.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace cort::io
