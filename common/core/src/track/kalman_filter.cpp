#include "cort/track/kalman_filter.hpp"

#include <algorithm>

#include <Eigen/LU>

namespace cort {

namespace {
// Keeps a box at least this wide and high so size-relative noise never collapses to zero.
constexpr double kMinSize = 1e-3;
}  // namespace

KalmanBoxFilter::KalmanBoxFilter(const Box& initial, const MotionNoise& noise, double vx, double vy) : noise_(noise) {
  const double w = std::max(initial.width(), kMinSize);
  const double h = std::max(initial.height(), kMinSize);
  x_ << initial.cx(), initial.cy(), w, h, vx, vy, 0.0, 0.0;
  State std;
  const double p = 2.0 * noise_.std_position;
  const double v = 10.0 * noise_.std_velocity;
  std << p * w, p * h, p * w, p * h, v * w, v * h, v * w, v * h;
  p_ = std.cwiseAbs2().asDiagonal();
}

void KalmanBoxFilter::predict() {
  for (int i = 2; i < 4; ++i) {
    if (x_(i) + x_(i + 4) <= kMinSize) x_(i + 4) = 0.0;
  }
  const double w = x_(2);
  const double h = x_(3);
  State std;
  const double p = noise_.std_position;
  const double v = noise_.std_velocity;
  std << p * w, p * h, p * w, p * h, v * w, v * h, v * w, v * h;

  // x' = F x with F = [I I; 0 I]; P' = F P F^T + Q, written blockwise to skip the zero blocks.
  x_.head<4>() += x_.tail<4>();
  const Eigen::Matrix4d p00 = p_.topLeftCorner<4, 4>();
  const Eigen::Matrix4d p01 = p_.topRightCorner<4, 4>();
  const Eigen::Matrix4d p10 = p_.bottomLeftCorner<4, 4>();
  const Eigen::Matrix4d p11 = p_.bottomRightCorner<4, 4>();
  p_.topLeftCorner<4, 4>() = p00 + p01 + p10 + p11;
  p_.topRightCorner<4, 4>() = p01 + p11;
  p_.bottomLeftCorner<4, 4>() = p10 + p11;
  p_.diagonal() += std.cwiseAbs2();
}

void KalmanBoxFilter::update(const Box& measured) {
  const double w = x_(2);
  const double h = x_(3);
  const double m = noise_.std_measurement;
  Eigen::Vector4d r;
  r << m * w, m * h, m * w, m * h;

  Eigen::Vector4d z;
  z << measured.cx(), measured.cy(), std::max(measured.width(), kMinSize),
      std::max(measured.height(), kMinSize);

  // H = [I 0], so S = P00 + R and the gain is P H^T S^-1 = P(:, 0:4) S^-1.
  Eigen::Matrix4d s = p_.topLeftCorner<4, 4>();
  s.diagonal() += r.cwiseAbs2();
  const Eigen::Matrix<double, 8, 4> pht = p_.leftCols<4>();
  // S is a 4x4 symmetric positive definite matrix: Eigen inverts it in closed form, which is
  // several times cheaper than a general solve at this size.
  const Eigen::Matrix<double, 8, 4> gain = pht.lazyProduct(s.inverse());
  x_ += gain * (z - x_.head<4>());
  // lazyProduct: at 8x4x8 Eigen would otherwise take its large-matrix GEMM path.
  p_ -= gain.lazyProduct(pht.transpose());
  // Symmetrise: keeps round-off from accumulating over a 24-hour run.
  p_ = 0.5 * (p_ + p_.transpose()).eval();
  x_(2) = std::max(x_(2), kMinSize);
  x_(3) = std::max(x_(3), kMinSize);
}

Box KalmanBoxFilter::box() const { return Box::fromCenter(x_(0), x_(1), x_(2), x_(3)); }

}  // namespace cort
