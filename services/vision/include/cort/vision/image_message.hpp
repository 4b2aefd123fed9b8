#pragma once
// cort/images samples to and from OpenCV images: raw BGR (fits the shared-memory segment on one
// host) or JPEG (for links between hosts).

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "cortPubSubTypes.h"

namespace cort::vision {

enum class ImageEncoding { Bgr8, Jpeg };

// Throws std::invalid_argument for "bgr8" and "jpeg" misspelt.
ImageEncoding parseImageEncoding(const std::string& name);

// `image`: 8-bit BGR. Throws std::invalid_argument for another type, std::runtime_error when JPEG
// encoding fails.
msg::Image toImageMessage(const cv::Mat& image, const std::string& stream, std::int64_t frame, ImageEncoding encoding,
                          int jpeg_quality = 90);

// Validates (dds::validate) and decodes. Throws std::invalid_argument naming cort/images, the
// stream and frame: a bad message, JPEG data that does not decode, a decoded size other than the
// header's width x height.
cv::Mat fromImageMessage(const msg::Image& message);

}  // namespace cort::vision
