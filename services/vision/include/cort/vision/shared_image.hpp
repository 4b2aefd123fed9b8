#pragma once
// Same-host raw images through Fast DDS data-sharing: cort::msg::SharedImage
// (idl/cort_shared_image.idl, bounded and plain: bgr8 up to 1280x720, unkeyed, so one topic per
// camera) and the QoS its endpoints need. With data-sharing on, a reader on the same host reads
// the writer's sample pool in /dev/shm: no serialization, no transport, no copy into a sample of
// its own when it takes with loans. Measured against cort/images (cort::msg::Image over the SHM
// transport) by tools/bench-images.sh: docs/results.md, "Images over DDS".
//
// The cost: the pool is allocated in full, history depth x 2.76 MB per writer (11 MB at
// kImagesDepth), and a reader on another host gets nothing through it (data-sharing is for one
// host; Fast DDS falls back to the transports for remote readers).

#include <cstdint>
#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <opencv2/core.hpp>

#include "cort/dds/qos.hpp"
#include "cort_shared_imagePubSubTypes.h"

namespace eprosima::fastdds::dds {
class Publisher;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace cort::vision {

// imagesQos(reliability) for one stream (the type has no key), PREALLOCATED memory (the type's
// fixed size), and DataSharingQosPolicy ON (`data_sharing`; Fast DDS refuses to create the
// endpoint when it cannot share) or OFF (the transports: the SHM one on this host).
eprosima::fastdds::dds::DataWriterQos sharedImageWriterQos(const eprosima::fastdds::dds::Publisher& publisher,
                                                           const std::string& topic, dds::Reliability reliability,
                                                           bool data_sharing);
eprosima::fastdds::dds::DataReaderQos sharedImageReaderQos(const eprosima::fastdds::dds::Subscriber& subscriber,
                                                           const std::string& topic, dds::Reliability reliability,
                                                           bool data_sharing);

// Fills `out` (a loaned sample: every field is set) with 8-bit BGR `image`. Throws
// std::invalid_argument for another type or an image larger than kSharedImageMaxBytes.
void toSharedImage(const cv::Mat& image, std::int64_t frame, std::int64_t stamp_ns, msg::SharedImage& out);

// A copy of the pixels. Throws std::invalid_argument naming the frame when width x height x 3
// is not `size` or exceeds the type's capacity.
cv::Mat fromSharedImage(const msg::SharedImage& image);

}  // namespace cort::vision
