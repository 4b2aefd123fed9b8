// cort/group/<group>/tracks as cort-tracker receives a remote solver's answer: a GroupTracks
// deserialized as Fast DDS does, then validated and converted (dds::toGroupReports).

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::GroupTracks message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    cort::StageTimings timings;
    (void)cort::dds::toGroupReports(message, &timings);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
