// readKittiSeqmap: KITTI's evaluate_tracking.seqmap.<split> (cort-eval).

#include <cstddef>
#include <cstdint>

#include "cort/io/formats.hpp"
#include "cort/metrics/kitti_dataset.hpp"
#include "fuzz_input.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile file;
  const std::string& path = file.write({reinterpret_cast<const char*>(data), size});
  try {
    for (const cort::metrics::SeqmapEntry& e : cort::metrics::readKittiSeqmap(path)) {
      cort::fuzz::expect(!e.name.empty(), "sequence name not empty");
      cort::fuzz::expect(e.num_frames >= 0 && e.num_frames <= cort::io::kMaxFrames, "length in 0..kMaxFrames");
    }
  } catch (const cort::io::ParseError&) {
  }
  return 0;
}
