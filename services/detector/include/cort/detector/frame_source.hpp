#pragma once
// FrameSource: the images cort-detector works on, from a folder of images, a video file or a
// camera, one at a time, with their frame numbers.
//
// A folder: its .png, .jpg, .jpeg and .bmp files in name order (a MOTChallenge img1/ folder
// reads in frame order), each must decode and have the first image's size. A video file: what
// OpenCV's videoio reads (Motion-JPEG AVI always; others through the FFmpeg or GStreamer
// backends Debian's OpenCV has). "camera:N": V4L2 device N. Errors name the file, or the camera.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace cort::detector {

class FrameSource {
 public:
  // Throws std::runtime_error naming the source when it cannot be opened: no such file or
  // folder, a folder without images, a video or camera OpenCV cannot open.
  explicit FrameSource(const std::string& source);

  // The next image into `image` (BGR, 8-bit) and its number (0, 1, ...); false at the end.
  // Throws std::runtime_error naming the file and frame when an image is gone (removed after the
  // folder was listed), does not decode or its size differs from the first, or when a camera
  // stops delivering (a camera has no end). A video that ends early (a truncated file) just ends.
  bool read(cv::Mat& image, std::int64_t& number);

  // The name a stream gets by default: the folder's (img1/ of a MOT sequence: the sequence's),
  // the video file's stem, or "cameraN".
  const std::string& name() const { return name_; }
  // Frames per second when the source says (a video's header, a MOT sequence's seqinfo.ini), else 0.
  double frameRate() const { return frame_rate_; }
  // Frames in all when known (a folder, a video's header), else 0.
  std::int64_t frameCount() const { return count_; }

 private:
  enum class Kind { Folder, Video, Camera } kind_;
  std::string source_, name_;
  std::vector<std::filesystem::path> files_;
  cv::VideoCapture capture_;
  double frame_rate_ = 0.0;
  std::int64_t count_ = 0, next_ = 0;
  cv::Size size_;
};

}  // namespace cort::detector
