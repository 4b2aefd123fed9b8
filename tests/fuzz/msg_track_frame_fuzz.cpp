// cort/tracks as cort-record (and the example subscribers) receive it: a TrackFrame deserialized
// as Fast DDS does, then validated and converted (dds::toFrameResult; cort-record's
// dds::validate + dds::toTrackReport per track).

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::TrackFrame message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    const cort::FrameResult result = cort::dds::toFrameResult(message);
    (void)result;
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
