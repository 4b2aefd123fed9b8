#include "cort/vision/image_message.hpp"

#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cort/dds/convert.hpp"
#include "cort/dds/message_keys.hpp"
#include "cort/dds/qos.hpp"

namespace cort::vision {

ImageEncoding parseImageEncoding(const std::string& name) {
  if (name == "bgr8") return ImageEncoding::Bgr8;
  if (name == "jpeg") return ImageEncoding::Jpeg;
  throw std::invalid_argument("image encoding '" + name + "' is neither bgr8 nor jpeg");
}

msg::Image toImageMessage(const cv::Mat& image, const std::string& stream, std::int64_t frame, ImageEncoding encoding,
                          int jpeg_quality) {
  if (image.empty() || image.type() != CV_8UC3) throw std::invalid_argument("an image to publish must be 8-bit BGR");
  msg::Image m;
  m.stream(stream);
  m.frame(frame);
  m.width(static_cast<std::uint32_t>(image.cols));
  m.height(static_cast<std::uint32_t>(image.rows));
  if (encoding == ImageEncoding::Bgr8) {
    m.encoding("bgr8");
    const cv::Mat contiguous = image.isContinuous() ? image : image.clone();
    m.data().assign(contiguous.data, contiguous.data + contiguous.total() * contiguous.elemSize());
  } else {
    m.encoding("jpeg");
    std::vector<uchar> bytes;
    if (!cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality}))
      throw std::runtime_error("cannot encode frame " + std::to_string(frame) + " as JPEG");
    m.data().assign(bytes.begin(), bytes.end());
  }
  return m;
}

cv::Mat fromImageMessage(const msg::Image& message) {
  try {
    dds::validate(message);
  } catch (const std::invalid_argument& e) {
    // validate() names the topic and frame; the stream too, as cort-tracker's refusals do.
    throw std::invalid_argument(std::string(e.what()) + " (stream '" + dds::printable(message.stream().c_str()) + "')");
  }
  const auto where = [&] {
    return std::string(dds::topic::kImages) + " stream '" + dds::printable(message.stream().c_str()) + "' frame " +
           std::to_string(message.frame()) + ": ";
  };
  const int w = static_cast<int>(message.width()), h = static_cast<int>(message.height());
  if (message.encoding() == "bgr8") {
    // validate() checked the byte count; the copy owns its pixels.
    return cv::Mat(h, w, CV_8UC3, const_cast<std::uint8_t*>(message.data().data())).clone();
  }
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(cv::Mat(1, static_cast<int>(message.data().size()), CV_8U,
                                   const_cast<std::uint8_t*>(message.data().data())),
                           cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty()) throw std::invalid_argument(where() + "the jpeg data does not decode");
  if (decoded.cols != w || decoded.rows != h)
    throw std::invalid_argument(where() + "the jpeg is " + std::to_string(decoded.cols) + "x" +
                                std::to_string(decoded.rows) + ", its header says " + std::to_string(w) + "x" +
                                std::to_string(h));
  return decoded;
}

}  // namespace cort::vision
