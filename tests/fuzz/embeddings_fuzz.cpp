// readEmbeddings on the sequence of a KITTI detection file, as cort-track -e reads them: the
// input is the detection file, a NUL byte, then the embeddings CSV. A failed read must leave the
// sequence unchanged, and the streaming readers must agree with the whole-file ones.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "cort/io/frame_streams.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"

namespace {

// What readEmbeddings may change: each frame's embedding matrix shape (frames and detections are
// never touched). Kept small: a sequence can have up to kMaxFrames frames.
using Shapes = std::vector<std::pair<Eigen::Index, Eigen::Index>>;
Shapes shapes(const cort::io::DetectionSequence& sequence) {
  Shapes out;
  out.reserve(sequence.frames.size());
  for (const cort::Frame& f : sequence.frames) out.emplace_back(f.embeddings.rows(), f.embeddings.cols());
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile detections_file, embeddings_file;
  static const cort::ClassNames classes(cort::config::loadConfigOrPreset("kitti").tracker.classes);
  const auto parts = cort::fuzz::splitParts(data, size, 2);
  if (parts.size() < 2) return 0;
  cort::io::DetectionSequence sequence;
  try {
    sequence = cort::io::readKittiDetections(detections_file.write(parts[0]), classes);
  } catch (const cort::io::ParseError&) {
    return 0;
  }
  const Shapes before = shapes(sequence);
  const std::size_t frames = sequence.frames.size();
  const std::string embeddings_path = embeddings_file.write(parts[1]);
  std::string whole_error;
  try {
    cort::io::readEmbeddings(embeddings_path, sequence);
    cort::fuzz::checkSequence(sequence, classes);
  } catch (const cort::io::ParseError& e) {
    whole_error = e.what();
    cort::fuzz::expect(sequence.frames.size() == frames && shapes(sequence) == before,
                       "a failed read leaves the sequence unchanged");
  }
  // Streamed as cort/app/sequence_stream.hpp checks it: the same embeddings or the same error,
  // unless rows are out of frame order (UnsortedInput: that input is read whole instead). Its
  // first pass reads the detections alone, so detections out of order are found before any
  // embedding row is judged against a frame that may still lack some of its detections.
  try {
    cort::io::FrameStream stream = cort::io::FrameStream::kitti(detections_file.path(), classes);
    cort::Frame frame;
    while (stream.next(frame)) {
    }
  } catch (const cort::io::UnsortedInput&) {
    return 0;
  } catch (const cort::io::ParseError&) {
    cort::fuzz::expect(false, "the detection stream accepts what the whole-file reader accepted");
  }
  try {
    cort::io::FrameStream stream = cort::io::FrameStream::kitti(detections_file.path(), classes);
    cort::io::EmbeddingStream embeddings(embeddings_path, 0, static_cast<std::int64_t>(frames), /*deferred_coverage=*/true);
    cort::Frame frame;
    std::size_t i = 0;
    // Judged once the streams have ended: a frame given before a row out of order turned up may
    // lack that row, and such input is not streamed.
    bool same = true;
    while (stream.next(frame)) {
      embeddings.attach(frame);
      if (whole_error.empty()) {
        const cort::Frame& expected = sequence.frames[i];
        same = same && frame.embeddings.rows() == expected.embeddings.rows() &&
               frame.embeddings.cols() == expected.embeddings.cols() && frame.embeddings == expected.embeddings;
      }
      ++i;
    }
    embeddings.finish();
    cort::fuzz::expect(whole_error.empty(), "the stream accepts only what the whole-file reader accepts");
    cort::fuzz::expect(same, "the stream's embeddings are the whole-file reader's");
  } catch (const cort::io::UnsortedInput&) {
  } catch (const cort::io::ParseError& e) {
    cort::fuzz::expect(whole_error == e.what(), "the stream's error is the whole-file reader's");
  }
  return 0;
}
