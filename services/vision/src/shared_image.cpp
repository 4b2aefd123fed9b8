#include "cort/vision/shared_image.hpp"

#include <cstring>
#include <stdexcept>

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

namespace cort::vision {

namespace {

template <class Qos>
void shareOrNot(Qos& qos, bool data_sharing) {
  if (data_sharing)
    qos.data_sharing().on("/dev/shm");  // the directory is not used by Fast DDS 2.9
  else
    qos.data_sharing().off();
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
}

std::size_t bgrBytes(std::uint64_t width, std::uint64_t height) { return static_cast<std::size_t>(width * height * 3); }

}  // namespace

eprosima::fastdds::dds::DataWriterQos sharedImageWriterQos(const eprosima::fastdds::dds::Publisher& publisher,
                                                           const std::string& topic, dds::Reliability reliability,
                                                           bool data_sharing) {
  auto qos = dds::writerQos(publisher, topic, dds::imagesQos(reliability).withMaxStreams(1));
  shareOrNot(qos, data_sharing);
  return qos;
}

eprosima::fastdds::dds::DataReaderQos sharedImageReaderQos(const eprosima::fastdds::dds::Subscriber& subscriber,
                                                           const std::string& topic, dds::Reliability reliability,
                                                           bool data_sharing) {
  auto qos = dds::readerQos(subscriber, topic, dds::imagesQos(reliability).withMaxStreams(1));
  shareOrNot(qos, data_sharing);
  return qos;
}

void toSharedImage(const cv::Mat& image, std::int64_t frame, std::int64_t stamp_ns, msg::SharedImage& out) {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("an image to publish must be 8-bit BGR");
  const std::size_t bytes = bgrBytes(static_cast<std::uint64_t>(image.cols), static_cast<std::uint64_t>(image.rows));
  if (bytes > msg::kSharedImageMaxBytes)
    throw std::invalid_argument(std::to_string(image.cols) + "x" + std::to_string(image.rows) + " bgr8 is " +
                                std::to_string(bytes) + " bytes; cort::msg::SharedImage holds " +
                                std::to_string(msg::kSharedImageMaxBytes));
  out.stamp_ns(stamp_ns);
  out.frame(frame);
  out.width(static_cast<std::uint32_t>(image.cols));
  out.height(static_cast<std::uint32_t>(image.rows));
  out.size(static_cast<std::uint32_t>(bytes));
  if (image.isContinuous()) {
    std::memcpy(out.data().data(), image.data, bytes);
  } else {
    const std::size_t row = bgrBytes(static_cast<std::uint64_t>(image.cols), 1);
    for (int y = 0; y < image.rows; ++y) std::memcpy(out.data().data() + row * static_cast<std::size_t>(y), image.ptr(y), row);
  }
}

cv::Mat fromSharedImage(const msg::SharedImage& image) {
  const std::size_t bytes = bgrBytes(image.width(), image.height());
  if (bytes != image.size() || bytes > msg::kSharedImageMaxBytes || image.width() == 0 || image.height() == 0)
    throw std::invalid_argument("shared image frame " + std::to_string(image.frame()) + ": " +
                                std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                                " bgr8 is not its size " + std::to_string(image.size()) + " (at most " +
                                std::to_string(msg::kSharedImageMaxBytes) + ")");
  return cv::Mat(static_cast<int>(image.height()), static_cast<int>(image.width()), CV_8UC3,
                 const_cast<std::uint8_t*>(image.data().data()))
      .clone();
}

}  // namespace cort::vision
