#pragma once
// ViewOutput: what cort-view writes, offline or live: the drawn frames as a Motion-JPEG video
// (opened at the first frame's size) and PNG snapshots DIR/frame-NNNNNN.png of the frames asked
// for, numbered as the tracks number them.

#include <cstdint>
#include <set>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace cort::tools {

class ViewOutput {
 public:
  struct Options {
    std::string video;                       // the .avi to write; empty: none
    std::string snapshots;                   // their folder, created here; empty: none
    std::set<std::int64_t> snapshot_frames;  // the frames snapshotted
  };
  // `rate`: the video's frames per second.
  ViewOutput(Options options, double rate);

  // Appends `image` (BGR 8-bit) to the video, and snapshots it when `frame` was asked for.
  // Throws std::runtime_error naming the file that cannot be written.
  void write(const cv::Mat& image, std::int64_t frame);
  // Closes the video (also done by the destructor).
  void close() { video_.release(); }

  std::int64_t written() const { return written_; }
  std::size_t snapshotsWritten() const { return snapshots_written_; }
  // "into V, snapshots in D" for the summary line ("" when neither).
  std::string describe() const;

 private:
  Options options_;
  double rate_;
  cv::VideoWriter video_;
  std::int64_t written_ = 0;
  std::size_t snapshots_written_ = 0;
};

// --snapshot-frames "10,50,120" as frame numbers. Throws std::invalid_argument naming an item
// that is not a frame number (>= 0).
std::set<std::int64_t> parseSnapshotFrames(const std::string& list);

}  // namespace cort::tools
