#pragma once
// FrameRefused: what Tracker::step and ClassSolver::step throw for a frame they will not track.
// It is thrown before any state changes (no filter predicted, no track aged or deleted, no id
// handed out, the last FrameResult untouched), so the caller may count it, say so, and go on
// with the next frame as if this one had never come. what() names the frame and the problem:
//   "frame 12, detection 3: box.x1 is 1e+200, outside [-1e+09, 1e+09]"
//   "frame 2: 100000 detections, more than limits.max_detections (4096)"
// It is a std::invalid_argument, so callers that catch bad input that way keep working.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace cort {

class FrameRefused : public std::invalid_argument {
 public:
  enum class Reason {
    Invalid,    // a class id, box, score or embedding the tracker does not accept
    OverLimit,  // more work than the configuration's limits.* allow
  };

  FrameRefused(Reason reason, std::int64_t frame, const std::string& message)
      : std::invalid_argument(message), reason_(reason), frame_(frame) {}

  Reason reason() const { return reason_; }
  std::int64_t frame() const { return frame_; }  // the frame's number, as the caller gave it

 private:
  Reason reason_;
  std::int64_t frame_;
};

}  // namespace cort
