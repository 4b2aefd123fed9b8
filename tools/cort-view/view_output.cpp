#include "view_output.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <opencv2/imgcodecs.hpp>

#include "cort/app/common_options.hpp"

namespace cort::tools {

ViewOutput::ViewOutput(Options options, double rate) : options_(std::move(options)), rate_(rate) {
  if (!options_.snapshots.empty()) std::filesystem::create_directories(options_.snapshots);
}

void ViewOutput::write(const cv::Mat& image, std::int64_t frame) {
  if (!options_.video.empty()) {
    if (!video_.isOpened() &&
        !video_.open(options_.video, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), rate_, image.size()))
      throw std::runtime_error(options_.video + ": cannot write the video");
    video_.write(image);
  }
  if (!options_.snapshots.empty() && options_.snapshot_frames.count(frame) != 0) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%06lld.png", static_cast<long long>(frame));
    const std::string path = (std::filesystem::path(options_.snapshots) / name).string();
    if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the snapshot");
    ++snapshots_written_;
  }
  ++written_;
}

std::string ViewOutput::describe() const {
  std::string text = options_.video.empty() ? "" : " into " + options_.video;
  if (!options_.snapshots.empty()) text += (text.empty() ? " snapshots in " : ", snapshots in ") + options_.snapshots;
  return text;
}

std::set<std::int64_t> parseSnapshotFrames(const std::string& list) {
  std::set<std::int64_t> frames;
  for (const std::string& item : app::splitList(list)) {
    std::size_t used = 0;
    long long f = -1;
    try {
      f = std::stoll(item, &used);
    } catch (const std::exception&) {
    }
    if (used != item.size() || f < 0) throw std::invalid_argument("--snapshot-frames: '" + item + "' is not a frame number");
    frames.insert(f);
  }
  return frames;
}

}  // namespace cort::tools
