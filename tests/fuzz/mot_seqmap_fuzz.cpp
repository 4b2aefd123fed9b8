// readMotSeqmap: TrackEval's MOTChallenge seqmaps (cort-eval --seqmap).

#include <cstddef>
#include <cstdint>

#include "cort/io/sequence.hpp"
#include "cort/metrics/mot_dataset.hpp"
#include "fuzz_input.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static cort::fuzz::InputFile file;
  const std::string& path = file.write({reinterpret_cast<const char*>(data), size});
  try {
    for (const std::string& name : cort::metrics::readMotSeqmap(path))
      cort::fuzz::expect(!name.empty(), "sequence name not empty");
  } catch (const cort::io::ParseError&) {
  }
  return 0;
}
