#include "cort/track/kalman_filter.hpp"

#include <gtest/gtest.h>

namespace cort {
namespace {

TEST(KalmanBoxFilter, StartsAtTheDetectionWithZeroVelocity) {
  const Box b{100, 50, 140, 130};
  KalmanBoxFilter f(b, MotionNoise{});
  EXPECT_EQ(f.box(), b);
  EXPECT_DOUBLE_EQ(f.vx(), 0.0);
  EXPECT_DOUBLE_EQ(f.vy(), 0.0);
}

TEST(KalmanBoxFilter, LearnsAConstantVelocity) {
  KalmanBoxFilter f(Box::fromXywh(100, 100, 40, 80), MotionNoise{});
  for (int t = 1; t <= 30; ++t) {
    f.predict();
    f.update(Box::fromXywh(100 + 5.0 * t, 100 + 2.0 * t, 40, 80));
  }
  EXPECT_NEAR(f.vx(), 5.0, 0.05);
  EXPECT_NEAR(f.vy(), 2.0, 0.05);
  EXPECT_NEAR(f.box().cx(), 100 + 150 + 20, 0.5);

  // Dead reckoning: three predictions move the box three velocity steps.
  const Box before = f.box();
  for (int i = 0; i < 3; ++i) f.predict();
  EXPECT_NEAR(f.box().cx() - before.cx(), 3 * f.vx(), 1e-9);
  EXPECT_NEAR(f.box().cy() - before.cy(), 3 * f.vy(), 1e-9);
  EXPECT_NEAR(f.box().width(), before.width(), 0.5);
}

TEST(KalmanBoxFilter, PredictionGrowsUncertaintyAndUpdateShrinksIt) {
  KalmanBoxFilter f(Box::fromXywh(0, 0, 50, 50), MotionNoise{});
  const double p0 = f.covariance()(0, 0);
  f.predict();
  const double p1 = f.covariance()(0, 0);
  EXPECT_GT(p1, p0);
  f.update(Box::fromXywh(0, 0, 50, 50));
  EXPECT_LT(f.covariance()(0, 0), p1);
  // Stays symmetric positive definite.
  EXPECT_TRUE(f.covariance().isApprox(f.covariance().transpose()));
  EXPECT_GT(f.covariance().diagonal().minCoeff(), 0.0);
}

TEST(KalmanBoxFilter, ShrinkingBoxNeverGoesNegativeWhileDeadReckoning) {
  KalmanBoxFilter f(Box::fromXywh(0, 0, 100, 100), MotionNoise{});
  for (int t = 1; t <= 15; ++t) {
    f.predict();
    f.update(Box::fromXywh(0, 0, 100 - 6.0 * t, 100 - 6.0 * t));
  }
  for (int i = 0; i < 200; ++i) {
    f.predict();
    ASSERT_TRUE(f.box().isValid()) << "after " << i << " predictions";
    ASSERT_GT(f.box().width(), 0.0);
  }
}

TEST(KalmanBoxFilter, ZeroSizeMeasurementStaysFinite) {
  KalmanBoxFilter f(Box{10, 10, 10, 10}, MotionNoise{});
  f.predict();
  f.update(Box{11, 11, 11, 11});
  EXPECT_TRUE(f.box().isValid());
  EXPECT_TRUE(f.state().allFinite());
}

}  // namespace
}  // namespace cort
