// cort/group/<group>/frames as cort-solver receives it: a GroupFrame deserialized as Fast DDS
// does, then validated as a batch and each frame converted (dds::toGroupFrame with the
// frame-level indices), as cort-solver steps them.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cort/dds/convert.hpp"
#include "cort/dds/group_state.hpp"
#include "dds_receive.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::GroupFrame message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    cort::dds::validate(message);
    cort::fuzz::expect(message.frames().size() <= cort::dds::kMaxBatchFrames, "a valid batch is bounded");
    std::size_t detections = 0;
    for (const cort::msg::GroupFrameEntry& entry : message.frames()) {
      std::vector<int> index;
      const cort::Frame frame = cort::dds::toGroupFrame(entry, &index);
      cort::fuzz::expect(index.size() == frame.detections.size(), "one frame-level index per detection");
      detections += frame.detections.size();
    }
    cort::fuzz::expect(detections <= cort::dds::kMaxDetections, "a valid batch's detections are bounded");
    // A hand-back's state (validated with the batch), as cort-solver converts it.
    if (!message.resume().empty()) (void)cort::dds::toGroupSnapshot(message.resume().front());
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
