#pragma once
// One sequence of an input (sequence_source.hpp) frame by frame, for the tools that track or
// replay it (cort-track, cort-replay): memory does not grow with the number of frames.
//
// The constructor reads the input once to check it: every ParseError the whole-file loader
// (loadSequence) gives comes from here, before any frame, with the same message, so a bad file
// still writes or publishes nothing; that pass also counts the frames and detections. Then
// next() reads the frames again, a block at a time (cort/io/frame_streams.hpp), and rewind()
// starts over (cort-track --repeat).
//
// Streaming needs the detection rows and the embedding rows sorted by frame. Rows out of frame
// order are legal in the files (every reader accepts them), so such an input is loaded whole,
// as before, with the same frames: streamed() says which, and the tools print a note. PointRCNN
// inputs (a file per class; the small KITTI dev split) are always loaded whole.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "cort/app/sequence_source.hpp"
#include "cort/io/frame_streams.hpp"
#include "cort/io/sequence.hpp"
#include "cort/tracker/class_names.hpp"

namespace cort::app {

class SequenceStream {
 public:
  // Throws io::ParseError for malformed files, as loadSequence.
  SequenceStream(const SequenceInput& input, const ClassNames& classes);

  std::size_t frameCount() const { return frame_count_; }
  std::uint64_t detectionCount() const { return detection_count_; }
  std::int64_t lastFrame() const { return first_frame_ + static_cast<std::int64_t>(frame_count_) - 1; }
  bool streamed() const { return !whole_; }

  // The next frame, or nullptr after the last; valid until the next call. Throws io::ParseError
  // only when a file changed since the check.
  const Frame* next();
  void rewind();

 private:
  void open();

  SequenceInput input_;
  ClassNames classes_;
  std::int64_t num_frames_ = 0;  // seqinfo length, 0 = up to the last row
  std::size_t frame_count_ = 0;
  std::uint64_t detection_count_ = 0;
  std::int64_t first_frame_ = 0;
  std::optional<io::DetectionSequence> whole_;  // when not streamed
  std::size_t whole_next_ = 0;
  std::optional<io::FrameStream> frames_;
  std::optional<io::EmbeddingStream> embeddings_;
  Frame frame_;
};

}  // namespace cort::app
