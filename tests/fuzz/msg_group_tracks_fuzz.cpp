// cort/group/<group>/tracks as cort-tracker receives a remote solver's answer: a GroupTracks
// deserialized as Fast DDS does, then validated as a batch (dds::validateBatch, what GroupLink
// checks on delivery) and each answer converted (dds::toGroupReports, at its step).

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::GroupTracks message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    cort::dds::validateBatch(message);
    for (const cort::msg::GroupTracksEntry& entry : message.frames()) {
      cort::StageTimings timings;
      try {
        (void)cort::dds::toGroupReports(entry, message.group(), &timings);
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
