// cort/tracker_config as cort-solver and cort-record receive it: a TrackerConfiguration
// deserialized as Fast DDS does, then checked and adopted (dds::fromConfigurationMessage: its
// YAML through the configuration loader, its fingerprint, class names and mode).

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/tracker_configuration.hpp"
#include "dds_receive.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::TrackerConfiguration message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    const cort::dds::AdoptedConfiguration adopted = cort::dds::fromConfigurationMessage(message);
    cort::fuzz::expect(adopted.fingerprint == message.fingerprint(), "adopted with the published fingerprint");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
