// readEmbeddings on the sequence of a KITTI detection file, as cort-track -e reads them: the
// input is the detection file, a NUL byte, then the embeddings CSV. A failed read must leave the
// sequence unchanged.

#include <cstddef>
#include <cstdint>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"

namespace {

bool sameFrames(const cort::io::DetectionSequence& a, const cort::io::DetectionSequence& b) {
  if (a.frames.size() != b.frames.size()) return false;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    if (a.frames[i].number != b.frames[i].number || a.frames[i].detections.size() != b.frames[i].detections.size() ||
        a.frames[i].embeddings.rows() != b.frames[i].embeddings.rows() ||
        a.frames[i].embeddings.cols() != b.frames[i].embeddings.cols())
      return false;
  }
  return true;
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
  const cort::io::DetectionSequence before = sequence;
  try {
    cort::io::readEmbeddings(embeddings_file.write(parts[1]), sequence);
    cort::fuzz::checkSequence(sequence, classes);
  } catch (const cort::io::ParseError&) {
    cort::fuzz::expect(sameFrames(before, sequence), "a failed read leaves the sequence unchanged");
  }
  return 0;
}
