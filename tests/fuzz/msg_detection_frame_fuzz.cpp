// cort/detections as cort-tracker (and cort-ping) receive it: a DetectionFrame deserialized as
// Fast DDS does, then validated and converted (dds::toFrame).

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::DetectionFrame message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    const cort::Frame frame = cort::dds::toFrame(message);
    (void)frame;
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
