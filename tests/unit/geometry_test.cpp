#include "cort/geometry/box_similarity.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace cort {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Geometry, OverlappingSquaresByHand) {
  // A = [0,2]^2, B = [1,3]^2: intersection 1, union 7, enclosing box [0,3]^2 of area 9,
  // centres (1,1) and (2,2) so rho^2 = 2, diagonal^2 c^2 = 18, equal aspect ratios so v = 0.
  const Box a{0, 0, 2, 2}, b{1, 1, 3, 3};
  EXPECT_DOUBLE_EQ(iou(a, b), 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(giou(a, b), 1.0 / 7.0 - 2.0 / 9.0);
  EXPECT_DOUBLE_EQ(diou(a, b), 1.0 / 7.0 - 2.0 / 18.0);
  EXPECT_DOUBLE_EQ(ciou(a, b), diou(a, b));
}

TEST(Geometry, CiouAspectTermByHand) {
  // A = 2x2 square, B = 4x2 at the same corner: intersection 4, union 8, IoU 0.5; centres
  // (1,1) and (2,1): rho^2 = 1, enclosing 4x2: c^2 = 20, so DIoU = 0.45.
  // v = 4/pi^2 (atan(2/2) - atan(4/2))^2, alpha = v / (0.5 + v).
  const Box a{0, 0, 2, 2}, b{0, 0, 4, 2};
  const double v = 4.0 / (kPi * kPi) * std::pow(std::atan(2.0) - kPi / 4.0, 2);
  EXPECT_DOUBLE_EQ(iou(a, b), 0.5);
  EXPECT_DOUBLE_EQ(diou(a, b), 0.45);
  EXPECT_NEAR(ciou(a, b), 0.45 - v * v / (0.5 + v), 1e-12);
  EXPECT_NEAR(ciou(a, b), 0.4467518, 1e-6);  // the same, evaluated by hand
}

TEST(Geometry, GiouOfDisjointBoxes) {
  // A = [0,1]^2, B = [2,3]x[0,1]: enclosing 3x1 = 3, union 2, GIoU = 0 - 1/3.
  EXPECT_DOUBLE_EQ(giou({0, 0, 1, 1}, {2, 0, 3, 1}), -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(iou({0, 0, 1, 1}, {2, 0, 3, 1}), 0.0);
}

TEST(Geometry, IdenticalBoxesScoreOne) {
  const Box a{10, 20, 50, 90};
  for (auto m : {BoxMetric::Iou, BoxMetric::Giou, BoxMetric::Diou, BoxMetric::Ciou}) {
    EXPECT_DOUBLE_EQ(similarity(m, a, a), 1.0) << toString(m);
  }
}

TEST(Geometry, CiouIsClampedSoTheCostStaysInZeroTwo) {
  // Far apart, one tall and one wide: the raw formula gives about -1.33.
  const Box tall{0, 0, 1, 10}, wide{1000, 0, 1010, 1};
  EXPECT_DOUBLE_EQ(ciou(tall, wide), -1.0);
  EXPECT_DOUBLE_EQ(1.0 - ciou(tall, wide), 2.0);
}

TEST(Geometry, DegenerateBoxesNeverGiveNaN) {
  const Box point{5, 5, 5, 5}, line{0, 0, 10, 0}, box{0, 0, 10, 10};
  for (auto m : {BoxMetric::Iou, BoxMetric::Giou, BoxMetric::Diou, BoxMetric::Ciou}) {
    EXPECT_TRUE(std::isfinite(similarity(m, point, point))) << toString(m);
    EXPECT_TRUE(std::isfinite(similarity(m, point, box))) << toString(m);
    EXPECT_TRUE(std::isfinite(similarity(m, line, box))) << toString(m);
    EXPECT_TRUE(std::isfinite(similarity(m, line, point))) << toString(m);
  }
  EXPECT_DOUBLE_EQ(iou(point, point), 0.0);  // empty union: no overlap to speak of
}

TEST(Geometry, PropertiesOnRandomBoxes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(0, 500), size(0.5, 200);
  for (int n = 0; n < 20000; ++n) {
    const Box a = Box::fromXywh(pos(rng), pos(rng), size(rng), size(rng));
    const Box b = Box::fromXywh(pos(rng), pos(rng), size(rng), size(rng));
    const double i = iou(a, b), g = giou(a, b), d = diou(a, b), c = ciou(a, b);
    ASSERT_GE(i, 0.0);
    ASSERT_LE(i, 1.0);
    ASSERT_GE(g, -1.0);
    ASSERT_LE(g, i + 1e-12);  // the penalties only subtract
    ASSERT_LE(d, i + 1e-12);
    ASSERT_LE(c, d + 1e-12);
    ASSERT_GE(c, -1.0);
    ASSERT_GE(d, -1.0);
    ASSERT_DOUBLE_EQ(iou(b, a), i);  // symmetric
    ASSERT_DOUBLE_EQ(giou(b, a), g);
    ASSERT_DOUBLE_EQ(diou(b, a), d);
    ASSERT_NEAR(ciou(b, a), c, 1e-12);
  }
}

TEST(Geometry, BoxConversions) {
  const Box b = Box::fromXywh(10, 20, 30, 40);
  EXPECT_DOUBLE_EQ(b.x2, 40);
  EXPECT_DOUBLE_EQ(b.y2, 60);
  EXPECT_DOUBLE_EQ(b.cx(), 25);
  EXPECT_DOUBLE_EQ(b.cy(), 40);
  EXPECT_EQ(Box::fromCenter(25, 40, 30, 40), b);
  EXPECT_TRUE(b.isValid());
  EXPECT_FALSE((Box{0, 0, -1, 5}).isValid());
  EXPECT_FALSE((Box{0, 0, NAN, 5}).isValid());
}

}  // namespace
}  // namespace cort
