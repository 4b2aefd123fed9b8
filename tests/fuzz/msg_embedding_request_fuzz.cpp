// cort/embedding_requests as cort-reid --mode lazy receives them: an EmbeddingRequest
// deserialized as Fast DDS does, then dds::validate against the joined frame's detection count
// (the input's first byte), as cort-reid runs it before it crops the listed detections. What
// passes must be safe to index with: ascending, unique, below the count.

#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t detections = data[0];
  cort::msg::EmbeddingRequest request;
  if (!cort::fuzz::receive(data + 1, size - 1, request)) return 0;
  try {
    cort::dds::validate(request, detections);
    const auto& index = request.detection_index();
    for (std::size_t i = 0; i < index.size(); ++i) {
      cort::fuzz::expect(index[i] >= 0 && static_cast<std::size_t>(index[i]) < detections, "index below the count");
      cort::fuzz::expect(i == 0 || index[i - 1] < index[i], "indices ascending and unique");
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
