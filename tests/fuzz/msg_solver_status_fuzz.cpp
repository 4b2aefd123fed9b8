// cort/solver_status as cort-tracker's SolverMonitor receives it: a SolverStatus deserialized as
// Fast DDS does, then dds::validate, as the monitor runs it before it reads `group` and
// `config_fingerprint`.

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::SolverStatus message;
  if (!cort::fuzz::receive(data, size, message)) return 0;
  try {
    cort::dds::validate(message);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
