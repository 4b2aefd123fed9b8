#pragma once
// TrackOverlay: draws tracks over video frames, as cort-view writes them: a box and an
// "ID class" label in a colour of the identity's own (the same id, the same colour, in every
// frame and every run), and a trail through the box's last bottom-centres.

#include <cstdint>
#include <deque>
#include <map>
#include <vector>

#include <opencv2/core.hpp>

#include "cort/io/sequence.hpp"

namespace cort::tools {

class TrackOverlay {
 public:
  // `trail`: how many past positions each identity's trail keeps (0: none).
  explicit TrackOverlay(int trail);

  // Draws `rows` (one frame's tracks, boxes in image pixels) onto `image` (BGR 8-bit). Frames
  // must come in order: the trails grow with each call; an id absent from a frame keeps its trail
  // until it has been away for `trail` frames.
  void draw(cv::Mat& image, std::int64_t frame, const std::vector<io::TrackedBox>& rows);

  // The colour of identity `id` (BGR): hues a golden angle apart, so neighbouring ids differ.
  static cv::Scalar colourOf(std::int64_t id);

 private:
  struct Trail {
    std::deque<cv::Point> points;
    std::int64_t last_frame = 0;
  };
  int trail_;
  std::map<std::int64_t, Trail> trails_;
};

}  // namespace cort::tools
