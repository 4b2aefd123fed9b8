#pragma once
// TrackingClock: the frame numbers a stream's cort::Tracker is stepped with, one run of the
// stream long.
//
// The core counts time in frame numbers: a gap of k numbers is k - 1 frames predicted across
// (ClassSolver). A DetectionFrame's number is that count unless the publisher knows better: when
// it gives `frame_rate` > 0 and its stamp is later than the previous frame's, the frames elapsed
// since the previous frame are
//     max(1, round((stamp_ns - previous stamp_ns) * frame_rate / 1e9))
// whatever the numbers say (a camera driver that numbers messages, not frames, or drops frames
// before numbering them). Otherwise it is the difference of the frame numbers.
//
// The clock starts at the run's first frame number and advances by that count per frame, so
// without frame rates it equals the frame numbers and the Tracker sees exactly what cort-track
// sees. One step never counts more than kMaxStep frames (beyond out_patience, an int, every
// track has ended anyway: the core caps the gap work there) and the clock saturates, so an absurd
// stamp or frame jump costs nothing and cannot overflow.
//
// A frame number not greater than the run's last one means the stream restarted (restarts()):
// the caller ends the run and starts a new clock.

#include <cstdint>

namespace cort::service {

class TrackingClock {
 public:
  static constexpr std::int64_t kMaxStep = std::int64_t{1} << 32;

  // The frames elapsed between two frames (>= 1): from the stamps when `frame_rate` > 0 (finite)
  // and the stamp increased, else from the numbers (`number` > `previous_number`).
  static std::int64_t steps(std::int64_t previous_number, std::int64_t previous_stamp_ns, std::int64_t number,
                            std::int64_t stamp_ns, float frame_rate);

  // True when a frame numbered `number` cannot continue this run: the run has a frame and
  // `number` is not greater than its last one.
  bool restarts(std::int64_t number) const { return started_ && number <= last_number_; }
  // The clock reading for the next frame of the run (arrival order; restarts(number) false).
  std::int64_t advance(std::int64_t number, std::int64_t stamp_ns, float frame_rate);

  bool started() const { return started_; }
  std::int64_t lastNumber() const { return last_number_; }
  std::int64_t lastStamp() const { return last_stamp_ns_; }
  std::int64_t now() const { return clock_; }

 private:
  bool started_ = false;
  std::int64_t last_number_ = 0;
  std::int64_t last_stamp_ns_ = 0;
  std::int64_t clock_ = 0;
};

}  // namespace cort::service
