#include "cort/detector/frame_source.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "cort/io/formats.hpp"

namespace cort::detector {

namespace {

bool isImageFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp";
}

}  // namespace

FrameSource::FrameSource(const std::string& source) : source_(source) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (source.rfind("camera:", 0) == 0) {
    const std::string digits = source.substr(7);
    if (digits.empty() || digits.size() > 3 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      throw std::runtime_error(source + ": a camera is camera:N, N a device number (/dev/videoN)");
    kind_ = Kind::Camera;
    name_ = "camera" + digits;
    if (!capture_.open(std::stoi(digits), cv::CAP_V4L2))
      throw std::runtime_error(source + ": cannot open the camera /dev/video" + digits);
    frame_rate_ = std::max(0.0, capture_.get(cv::CAP_PROP_FPS));
    return;
  }
  const fs::path path(source);
  if (fs::is_directory(path, ec)) {
    kind_ = Kind::Folder;
    for (const auto& entry : fs::directory_iterator(path, ec))
      if (entry.is_regular_file(ec) && isImageFile(entry.path())) files_.push_back(entry.path());
    if (ec) throw std::runtime_error(source + ": cannot list the folder: " + ec.message());
    if (files_.empty()) throw std::runtime_error(source + ": no .png, .jpg, .jpeg or .bmp images in the folder");
    std::sort(files_.begin(), files_.end());
    count_ = static_cast<std::int64_t>(files_.size());
    const fs::path folder = fs::absolute(path, ec).lexically_normal();
    const fs::path dir = folder.filename().empty() ? folder.parent_path() : folder;
    // img1/ of a MOTChallenge sequence: the sequence's name and rate.
    if (dir.filename() == "img1" && fs::exists(dir.parent_path() / "seqinfo.ini", ec)) {
      name_ = dir.parent_path().filename().string();
      frame_rate_ = io::readSeqInfo((dir.parent_path() / "seqinfo.ini").string()).frame_rate;
    } else {
      name_ = dir.filename().string();
    }
    return;
  }
  if (!fs::exists(path, ec)) throw std::runtime_error(source + ": no such file or folder");
  kind_ = Kind::Video;
  name_ = path.stem().string();
  if (!capture_.open(source)) throw std::runtime_error(source + ": not a video OpenCV can read");
  frame_rate_ = std::max(0.0, capture_.get(cv::CAP_PROP_FPS));
  count_ = std::max<std::int64_t>(0, static_cast<std::int64_t>(capture_.get(cv::CAP_PROP_FRAME_COUNT)));
}

bool FrameSource::read(cv::Mat& image, std::int64_t& number) {
  std::string where = source_;
  if (kind_ == Kind::Folder) {
    if (next_ >= count_) return false;
    const auto& file = files_[static_cast<std::size_t>(next_)];
    where = file.string();
    image = cv::imread(where, cv::IMREAD_COLOR);
    std::error_code ec;
    if (image.empty() && !std::filesystem::exists(file, ec))
      throw std::runtime_error(where + ": frame " + std::to_string(next_) + " is gone (removed after the folder was listed)");
    if (image.empty()) throw std::runtime_error(where + ": not an image OpenCV can decode");
  } else if (!capture_.read(image) || image.empty()) {
    if (kind_ == Kind::Camera)
      throw std::runtime_error(source_ + ": the camera stopped delivering frames after frame " +
                               std::to_string(next_ - 1));
    return false;  // the end of the video
  }
  if (size_.area() == 0) size_ = image.size();
  if (image.size() != size_)
    throw std::runtime_error(where + ": frame " + std::to_string(next_) + " is " + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + ", the stream's first was " + std::to_string(size_.width) +
                             "x" + std::to_string(size_.height));
  number = next_++;
  return true;
}

}  // namespace cort::detector
