// readKittiDetections (cort-track, cort-replay and cort-bench input) on the classes of the kitti
// preset: every accepted file must give a well-formed DetectionSequence, and the streaming reader
// the same frames or the same error (stream_agreement.hpp).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"
#include "stream_agreement.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile file;
  static const cort::ClassNames classes(cort::config::loadConfigOrPreset("kitti").tracker.classes);
  const std::string& path = file.write({reinterpret_cast<const char*>(data), size});
  std::optional<cort::io::DetectionSequence> whole;
  std::string whole_error;
  try {
    const cort::io::DetectionSequence sequence = cort::io::readKittiDetections(path, classes);
    cort::fuzz::checkSequence(sequence, classes);
    cort::fuzz::expect(sequence.first_frame == 0, "KITTI frames are 0-based");
    whole = sequence;
  } catch (const cort::io::ParseError& e) {
    whole_error = e.what();
  }
  cort::fuzz::checkStreamAgrees(whole, whole_error, [&] { return cort::io::FrameStream::kitti(path, classes); });
  return 0;
}
