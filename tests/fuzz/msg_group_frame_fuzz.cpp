// cort/group/<group>/frames as cort-solver receives it: a GroupFrame deserialized as Fast DDS
// does, then validated and converted (dds::toGroupFrame with the frame-level indices).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::GroupFrame message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    std::vector<int> index;
    const cort::Frame frame = cort::dds::toGroupFrame(message, &index);
    cort::fuzz::expect(index.size() == frame.detections.size(), "one frame-level index per detection");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
