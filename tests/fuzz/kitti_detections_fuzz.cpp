// readKittiDetections (cort-track, cort-replay and cort-bench input) on the classes of the kitti
// preset: every accepted file must give a well-formed DetectionSequence.

#include <cstddef>
#include <cstdint>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile file;
  static const cort::ClassNames classes(cort::config::loadConfigOrPreset("kitti").tracker.classes);
  const std::string& path = file.write({reinterpret_cast<const char*>(data), size});
  try {
    const cort::io::DetectionSequence sequence = cort::io::readKittiDetections(path, classes);
    cort::fuzz::checkSequence(sequence, classes);
    cort::fuzz::expect(sequence.first_frame == 0, "KITTI frames are 0-based");
  } catch (const cort::io::ParseError&) {
  }
  return 0;
}
