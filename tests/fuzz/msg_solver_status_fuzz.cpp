// cort/solver_status as cort-tracker's SolverMonitor receives it: a SolverStatus deserialized as
// Fast DDS does. The monitor validates nothing further (it reads `group` and
// `config_fingerprint` as they are), so deserialization and the key are all there is to check.

#include <cstddef>
#include <cstdint>

#include "dds_receive.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cort::msg::SolverStatus message;
  (void)cort::fuzz::receive(data, size, message);
  return 0;
}
