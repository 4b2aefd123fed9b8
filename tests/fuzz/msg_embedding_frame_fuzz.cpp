// cort/embeddings with its cort/detections frame, as cort-tracker joins them: a DetectionFrame
// and an EmbeddingFrame deserialized as Fast DDS does, then validated and converted together
// (dds::toFrame(detections, &embeddings)). The input's first two bytes are the DetectionFrame
// payload's length (little-endian), then that payload, then the EmbeddingFrame's.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "cort/dds/convert.hpp"
#include "dds_receive.hpp"
#include "expect.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t detections_size = std::min<std::size_t>(data[0] | (data[1] << 8), size - 2);
  const std::uint8_t* detections_data = data + 2;
  cort::msg::EmbeddingFrame embeddings;
  // The embeddings first: a tracker receives them whether or not the detections deserialize.
  if (!cort::fuzz::receive(detections_data + detections_size,
                                                                  size - 2 - detections_size, embeddings))
    return 0;
  cort::msg::DetectionFrame detections;
  if (!cort::fuzz::receive(detections_data, detections_size, detections))
    return 0;
  try {
    const cort::Frame frame = cort::dds::toFrame(detections, &embeddings);
    cort::fuzz::expect(frame.embeddings.rows() == 0 ||
                           frame.embeddings.rows() == static_cast<Eigen::Index>(frame.detections.size()),
                       "embeddings absent or one row per detection");
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
