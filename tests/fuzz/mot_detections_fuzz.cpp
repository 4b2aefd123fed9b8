// readMotDetections: MOTChallenge det.txt, alone (length from the last row) and padded to a
// seqinfo.ini length taken from the input's first byte, as cort-track reads a MOT sequence; the
// streaming reader gives the same frames or the same error (stream_agreement.hpp).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"
#include "stream_agreement.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile file;
  static const cort::ClassNames classes({"pedestrian"});
  if (size == 0) return 0;
  const std::int64_t num_frames = data[0];  // 0: no seqinfo.ini
  const std::string& path = file.write({reinterpret_cast<const char*>(data) + 1, size - 1});
  std::optional<cort::io::DetectionSequence> whole;
  std::string whole_error;
  try {
    const cort::io::DetectionSequence sequence = cort::io::readMotDetections(path, 0, num_frames);
    cort::fuzz::checkSequence(sequence, classes);
    cort::fuzz::expect(sequence.first_frame == 1, "MOT frames are 1-based");
    cort::fuzz::expect(num_frames == 0 || static_cast<std::int64_t>(sequence.frames.size()) == num_frames,
                       "padded to the seqinfo.ini length");
    whole = sequence;
  } catch (const cort::io::ParseError& e) {
    whole_error = e.what();
  }
  cort::fuzz::checkStreamAgrees(whole, whole_error, [&] { return cort::io::FrameStream::mot(path, 0, num_frames); });
  return 0;
}
