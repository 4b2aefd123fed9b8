#include "cort/app/sequence_stream.hpp"

#include <utility>

#include "cort/io/formats.hpp"

namespace cort::app {

namespace {

io::FrameStream openFrames(const SequenceInput& input, const ClassNames& classes, std::int64_t num_frames) {
  // MOT detections carry no class: they are the first configured class (as loadSequence).
  if (input.format == InputFormat::Mot) return io::FrameStream::mot(input.path, 0, num_frames);
  return io::FrameStream::kitti(input.path, classes, num_frames);
}

}  // namespace

SequenceStream::SequenceStream(const SequenceInput& input, const ClassNames& classes)
    : input_(input), classes_(classes) {
  if (input.format == InputFormat::PointRcnn) {
    whole_ = loadSequence(input, classes);
  } else {
    if (input.format == InputFormat::Mot && !input.seqinfo.empty()) num_frames_ = io::readSeqInfo(input.seqinfo).length;
    try {
      // The check: the detections alone first (their errors come first, as in loadSequence),
      // then the embeddings against them, with coverage judged after every row, as readEmbeddings.
      io::FrameStream frames = openFrames(input, classes, num_frames_);
      first_frame_ = frames.firstFrame();
      Frame frame;
      while (frames.next(frame)) {
        ++frame_count_;
        detection_count_ += frame.detections.size();
      }
      if (!input.embeddings.empty()) {
        io::FrameStream again = openFrames(input, classes, num_frames_);
        io::EmbeddingStream embeddings(input.embeddings, first_frame_, static_cast<std::int64_t>(frame_count_),
                                       /*deferred_coverage=*/true);
        while (again.next(frame)) embeddings.attach(frame);
        embeddings.finish();
      }
    } catch (const io::UnsortedInput&) {
      // Legal but not streamable: loaded whole, which also reports any later bad row.
      frame_count_ = 0;
      detection_count_ = 0;
      whole_ = loadSequence(input, classes);
    }
  }
  if (whole_) {
    frame_count_ = whole_->frames.size();
    detection_count_ = 0;
    for (const Frame& f : whole_->frames) detection_count_ += f.detections.size();
  }
  open();
}

void SequenceStream::open() {
  whole_next_ = 0;
  if (whole_) return;
  frames_.reset();
  embeddings_.reset();
  frames_.emplace(openFrames(input_, classes_, num_frames_));
  if (!input_.embeddings.empty())
    embeddings_.emplace(input_.embeddings, first_frame_, static_cast<std::int64_t>(frame_count_));
}

void SequenceStream::rewind() { open(); }

const Frame* SequenceStream::next() {
  if (whole_) return whole_next_ < whole_->frames.size() ? &whole_->frames[whole_next_++] : nullptr;
  if (!frames_->next(frame_)) {
    if (embeddings_) embeddings_->finish();
    return nullptr;
  }
  if (embeddings_) embeddings_->attach(frame_);
  return &frame_;
}

}  // namespace cort::app
