#pragma once
// Constant-velocity Kalman filter over the box centre and size, one step per frame.
//
// State x = [cx, cy, w, h, vcx, vcy, vw, vh]; measurement z = [cx, cy, w, h]. Process and
// measurement noise scale with the box's own width and height (as in DeepSORT and BoT-SORT), so
// one set of parameters works for a 20 px pedestrian and a 400 px truck alike. All matrices are
// fixed-size: a filter never allocates.

#include <Eigen/Core>

#include "cort/geometry/box.hpp"

namespace cort {

// Standard deviations as fractions of the box size (configuration section `motion`).
struct MotionNoise {
  double std_position = 1.0 / 20.0;     // process noise on cx, cy, w, h per frame
  double std_velocity = 1.0 / 160.0;    // process noise on the velocities per frame
  double std_measurement = 1.0 / 20.0;  // detector noise on cx, cy, w, h
};

class KalmanBoxFilter {
 public:
  using State = Eigen::Matrix<double, 8, 1>;
  using Covariance = Eigen::Matrix<double, 8, 8>;

  KalmanBoxFilter() = default;
  // At `initial`, its centre moving at (vx, vy) pixels per frame, its size still.
  KalmanBoxFilter(const Box& initial, const MotionNoise& noise, double vx = 0.0, double vy = 0.0);
  // A filter at a given state and covariance (a restored snapshot).
  KalmanBoxFilter(const State& state, const Covariance& covariance, const MotionNoise& noise)
      : noise_(noise), x_(state), p_(covariance) {}

  // Advances one frame. Sizes never go negative: a shrinking velocity that would cross zero is
  // stopped first, so dead reckoning through a long occlusion keeps a usable box.
  void predict();
  void update(const Box& measured);

  Box box() const;
  double vx() const { return x_(4); }
  double vy() const { return x_(5); }
  const State& state() const { return x_; }
  const Covariance& covariance() const { return p_; }

 private:
  MotionNoise noise_;
  State x_ = State::Zero();
  Covariance p_ = Covariance::Identity();
};

}  // namespace cort
