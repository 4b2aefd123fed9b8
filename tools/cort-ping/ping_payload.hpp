#pragma once
// What cort-ping sends: detections (the pipeline's cort::msg::DetectionFrame, the default), an
// image as cort/images carries it (cort::msg::Image, bgr8 or JPEG, through
// vision::toImageMessage / fromImageMessage), or the bounded cort::msg::SharedImage
// (idl/cort_shared_image.idl) with Fast DDS data-sharing on or off.

#include <cstdint>

#include <opencv2/core.hpp>

#include "cort/app/latency_histogram.hpp"
#include "cort/vision/image_message.hpp"

namespace cort::tools {

enum class PingPayload { Detections, Image, SharedImage };

struct PingImageOptions {
  int width = 1280;
  int height = 720;
  vision::ImageEncoding encoding = vision::ImageEncoding::Bgr8;
  int jpeg_quality = 90;
  bool data_sharing = false;  // SharedImage: DataSharingQosPolicy on (else off: the SHM transport)
};

// Percentiles of a time in microseconds. Plain data: it crosses the pipe between the processes.
struct PingTimes {
  double p50_us = 0, p99_us = 0, max_us = 0, mean_us = 0;
};
PingTimes timesOf(const app::LatencyHistogram& histogram);

// The image every message carries: width x height 8-bit BGR, deterministic. Gradients, a few
// flat boxes and per-pixel noise (sigma 6), so JPEG sizes and times are a camera frame's rather
// than a flat image's.
cv::Mat pingImage(int width, int height);

}  // namespace cort::tools
