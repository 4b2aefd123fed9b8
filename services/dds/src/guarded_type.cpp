#include "cort/dds/guarded_type.hpp"

#include <cstdio>

namespace cort::dds::detail {

std::string encodingProblem(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  if (payload.data == nullptr || payload.length < 2) return {};
  const unsigned char* p = payload.data;
  if (p[0] == 0 && p[1] <= 1) return {};
  char kind[8];
  std::snprintf(kind, sizeof(kind), "0x%02x%02x", static_cast<unsigned>(p[0]), static_cast<unsigned>(p[1]));
  return std::string("its encapsulation ") + kind + " is not plain CDR (0x0000 or 0x0001, what the types are read as)";
}

std::string keyLengthProblem(const eprosima::fastrtps::rtps::SerializedPayload_t& payload, const char* field,
                             std::size_t bound) {
  // Plain CDR: 2 bytes of encapsulation kind (0 0 big-endian, 0 1 little-endian), 2 of options,
  // then the first member: a string's uint32 length (its NUL included) and its bytes.
  constexpr std::size_t kHeader = 8;
  if (payload.data == nullptr || payload.length < kHeader) return {};
  const unsigned char* p = payload.data;
  if (p[0] != 0 || p[1] > 1) return {};
  const std::uint32_t length = p[1] == 1 ? (std::uint32_t{p[4]} | std::uint32_t{p[5]} << 8 |
                                            std::uint32_t{p[6]} << 16 | std::uint32_t{p[7]} << 24)
                                         : (std::uint32_t{p[4]} << 24 | std::uint32_t{p[5]} << 16 |
                                            std::uint32_t{p[6]} << 8 | std::uint32_t{p[7]});
  if (length <= bound + 1) return {};
  constexpr std::size_t kShown = 32;
  const std::size_t available = payload.length - kHeader;
  const std::string_view start(reinterpret_cast<const char*>(p + kHeader), available < kShown ? available : kShown);
  return std::string(field) + " is " + std::to_string(length - 1) + " bytes, longer than its bound of " +
         std::to_string(bound) + " ('" + printable(start, kShown) + "...')";
}

std::string sizeProblem(std::size_t read, std::size_t content) {
  return "its " + std::to_string(read) + " bytes hold " + std::to_string(content) +
         " bytes of content (a bounded string longer than its bound, or a NUL inside a string)";
}

}  // namespace cort::dds::detail
