// readEmbeddings on the sequence of a KITTI detection file, as cort-track -e reads them: the
// input is the detection file, a NUL byte, then the embeddings CSV. A failed read must leave the
// sequence unchanged.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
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
  try {
    cort::io::readEmbeddings(embeddings_file.write(parts[1]), sequence);
    cort::fuzz::checkSequence(sequence, classes);
  } catch (const cort::io::ParseError&) {
    cort::fuzz::expect(sequence.frames.size() == frames && shapes(sequence) == before,
                       "a failed read leaves the sequence unchanged");
  }
  return 0;
}
