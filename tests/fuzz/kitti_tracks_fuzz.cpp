// readKittiTracks: KITTI label_02 ground truth and tracker results (cort-eval, the tests).

#include <cstddef>
#include <cstdint>

#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile file;
  const std::string& path = file.write({reinterpret_cast<const char*>(data), size});
  try {
    cort::fuzz::checkTrackedBoxes(cort::io::readKittiTracks(path), 0, /*allow_inverted=*/true);
  } catch (const cort::io::ParseError&) {
  }
  return 0;
}
