// Pose3 / Pose2 conventions (REP 103) and angle wrapping.
#include "flsim/geometry/pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace flsim {
namespace {

void expectPoseNear(const Pose3& a, const Pose3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
  EXPECT_NEAR(wrapAngle(a.roll - b.roll), 0.0, tol);
  EXPECT_NEAR(wrapAngle(a.pitch - b.pitch), 0.0, tol);
  EXPECT_NEAR(wrapAngle(a.yaw - b.yaw), 0.0, tol);
}

TEST(Pose3, RoundTripThroughIsometry) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-50.0, 50.0), ang(-3.1, 3.1), pitch(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    Pose3 p;
    p.x = pos(rng), p.y = pos(rng), p.z = pos(rng);
    p.roll = ang(rng), p.pitch = pitch(rng), p.yaw = ang(rng);
    const Pose3 q = Pose3::fromIsometry(p.toIsometry());
    expectPoseNear(p, q, 1e-9);
  }
}

TEST(Pose3, RoundTripWithRollAndPitch) {
  Pose3 p;
  p.x = 1.0, p.y = -2.0, p.z = 3.0;
  p.roll = degToRad(30.0), p.pitch = degToRad(-20.0), p.yaw = degToRad(135.0);
  const Pose3 q = Pose3::fromIsometry(p.toIsometry());
  expectPoseNear(p, q, 1e-12);
  // And the other way: an isometry -> pose -> isometry is the same matrix.
  const Isometry3 X = p.toIsometry();
  const Isometry3 Y = Pose3::fromIsometry(X).toIsometry();
  EXPECT_LT((X.matrix() - Y.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Pose3, ToIsometryIsRigid) {
  Pose3 p;
  p.roll = 0.3, p.pitch = -0.7, p.yaw = 2.1;
  const Eigen::Matrix3d R = p.toIsometry().linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(Pose3, Rep103YawTurnsXToPlusY) {
  Pose3 p;
  p.yaw = degToRad(90.0);
  const Vector3 x_M = p.toIsometry().linear() * Vector3::UnitX();
  EXPECT_NEAR(x_M.x(), 0.0, 1e-12);
  EXPECT_NEAR(x_M.y(), 1.0, 1e-12);
  EXPECT_NEAR(x_M.z(), 0.0, 1e-12);
}

TEST(Pose3, Rep103PositivePitchPointsXDown) {
  Pose3 p;
  p.pitch = degToRad(10.0);
  const Vector3 x_M = p.toIsometry().linear() * Vector3::UnitX();
  EXPECT_NEAR(x_M.z(), -std::sin(degToRad(10.0)), 1e-12);
  EXPECT_NEAR(x_M.x(), std::cos(degToRad(10.0)), 1e-12);
  EXPECT_LT(x_M.z(), 0.0);
}

TEST(Pose3, Rep103PositiveRollTurnsYUp) {
  Pose3 p;
  p.roll = degToRad(90.0);
  const Vector3 y_M = p.toIsometry().linear() * Vector3::UnitY();
  EXPECT_NEAR(y_M.z(), 1.0, 1e-12);
}

TEST(Pose3, TranslationIsPosition) {
  Pose3 p;
  p.x = 4.0, p.y = -5.0, p.z = -26.0, p.yaw = 1.0;
  const Vector3 t = p.toIsometry().translation();
  EXPECT_DOUBLE_EQ(t.x(), 4.0);
  EXPECT_DOUBLE_EQ(t.y(), -5.0);
  EXPECT_DOUBLE_EQ(t.z(), -26.0);
}

TEST(Pose3, IsFinite) {
  Pose3 p;
  EXPECT_TRUE(p.isFinite());
  p.yaw = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p.isFinite());
  p.yaw = 0.0;
  p.z = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(p.isFinite());
}

TEST(WrapAngle, RangeIsHalfOpenMinusPiToPi) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), -kPi);
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), -kPi);
  EXPECT_NEAR(wrapAngle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrapAngle(-3.0 * kPi / 2.0), kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrapAngle(2.0 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(wrapAngle(-100.0 * kPi + 0.25), 0.25, 1e-9);
}

TEST(WrapAngle, RandomValuesStayInRangeAndKeepDirection) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-50.0, 50.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = ang(rng);
    const double w = wrapAngle(a);
    ASSERT_GE(w, -kPi) << a;
    ASSERT_LT(w, kPi) << a;
    ASSERT_NEAR(std::cos(w), std::cos(a), 1e-9);
    ASSERT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(WrapAngle, EdgeValuesJustBelowMinusPiStayBelowPi) {
  // One ulp below -pi (and a few ulps around +-pi) must still land in [-pi, pi).
  const double inf = std::numeric_limits<double>::infinity();
  const double edges[] = {std::nextafter(-kPi, -inf), std::nextafter(kPi, inf),       std::nextafter(kPi, -inf),
                          std::nextafter(-kPi, inf),  std::nextafter(3.0 * kPi, inf), std::nextafter(-3.0 * kPi, -inf)};
  for (double a : edges) {
    const double w = wrapAngle(a);
    EXPECT_GE(w, -kPi) << a;
    EXPECT_LT(w, kPi) << "wrapAngle(" << a << ") = " << w;
  }
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-100.0, 100.0), ang(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    const Pose2 p{pos(rng), pos(rng), ang(rng)};
    for (const Pose2& e : {p * p.inverse(), p.inverse() * p}) {
      EXPECT_NEAR(e.x, 0.0, 1e-9);
      EXPECT_NEAR(e.y, 0.0, 1e-9);
      EXPECT_NEAR(wrapAngle(e.yaw), 0.0, 1e-12);
    }
  }
}

TEST(Pose2, ComposeMatchesIsometryProduct) {
  const Pose2 a{1.0, 2.0, degToRad(90.0)};
  const Pose2 b{3.0, 0.5, degToRad(45.0)};
  const Pose2 c = a * b;
  // Known value: b's translation turned by 90 deg is (-0.5, 3).
  EXPECT_NEAR(c.x, 0.5, 1e-12);
  EXPECT_NEAR(c.y, 5.0, 1e-12);
  EXPECT_NEAR(c.yaw, degToRad(135.0), 1e-12);
  const Isometry3 Xc = a.toIsometry(0.0) * b.toIsometry(0.0);
  EXPECT_LT((Xc.matrix() - c.toIsometry(0.0).matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Pose2, ComposeWrapsYaw) {
  const Pose2 a{0.0, 0.0, degToRad(170.0)};
  const Pose2 b{0.0, 0.0, degToRad(20.0)};
  const Pose2 c = a * b;
  EXPECT_NEAR(c.yaw, degToRad(-170.0), 1e-12);
}

TEST(Pose2, ToIsometryLiftsAtHeight) {
  const Pose2 p{3.0, -4.0, degToRad(30.0)};
  const Isometry3 X = p.toIsometry(-26.0);
  EXPECT_DOUBLE_EQ(X.translation().x(), 3.0);
  EXPECT_DOUBLE_EQ(X.translation().y(), -4.0);
  EXPECT_DOUBLE_EQ(X.translation().z(), -26.0);
  const Pose3 q = Pose3::fromIsometry(X);
  EXPECT_NEAR(q.roll, 0.0, 1e-12);
  EXPECT_NEAR(q.pitch, 0.0, 1e-12);
  EXPECT_NEAR(q.yaw, degToRad(30.0), 1e-12);
  // z axis stays vertical, x axis turned by yaw in the horizontal plane.
  EXPECT_NEAR((X.linear() * Vector3::UnitZ() - Vector3::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X.linear() * Vector3::UnitX() - Vector3(std::cos(p.yaw), std::sin(p.yaw), 0)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace flsim
