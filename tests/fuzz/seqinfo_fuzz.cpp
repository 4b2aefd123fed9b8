// readSeqInfo: MOTChallenge seqinfo.ini (cort-track, cort-replay, cort-eval).

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile file;
  const std::string& path = file.write({reinterpret_cast<const char*>(data), size});
  try {
    const cort::io::SeqInfo info = cort::io::readSeqInfo(path);
    cort::fuzz::expect(info.length >= 0 && info.length <= cort::io::kMaxFrames, "seqLength in 0..kMaxFrames");
    cort::fuzz::expect(info.frame_rate == 0.0 || (std::isfinite(info.frame_rate) && info.frame_rate > 0.0),
                       "frameRate absent or positive");
    cort::fuzz::expect(info.width >= 0 && info.height >= 0, "image size not negative");
  } catch (const cort::io::ParseError&) {
  }
  return 0;
}
