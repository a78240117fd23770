// The odometry motion model: sampled increments have the configured mean and covariance.
#include "flsim/pf/motion_model.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

namespace flsim {
namespace {

// Sample mean and covariance of the per-particle increments X_start^-1 X_i.
struct Moments {
  Eigen::Vector3d mean;
  Eigen::Matrix3d cov;
};

Moments sampleIncrements(const MotionNoise& noise, const Pose2& start, const Pose2& u, size_t n, uint64_t seed) {
  ParticleSet p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) p.setPose(i, start);
  PfRng rng(seed);
  predict(noise, u, p, rng);
  std::vector<Eigen::Vector3d> d(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Pose2 inc = start.inverse() * p.pose(i);
    d[i] = Eigen::Vector3d(inc.x, inc.y, wrapAngle(inc.yaw));
    mean += d[i];
  }
  mean /= double(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : d) cov += (v - mean) * (v - mean).transpose();
  return {mean, cov / double(n - 1)};
}

TEST(MotionModel, StdGrowsWithTranslationAndRotation) {
  MotionNoise n;
  n.alpha1 = 0.01, n.alpha2 = 0.04, n.alpha3 = 0.09, n.alpha4 = 0.16;
  n.min_translation_std_m = 0.0, n.min_rotation_std_rad = 0.0;
  const IncrementStd s = incrementStd(n, Pose2{0.3, -0.4, 0.2});  // t = 0.5, r = 0.2
  EXPECT_NEAR(s.translation_m, std::sqrt(0.09 * 0.25 + 0.16 * 0.04), 1e-15);
  EXPECT_NEAR(s.rotation_rad, std::sqrt(0.01 * 0.04 + 0.04 * 0.25), 1e-15);
  n.min_translation_std_m = 0.03, n.min_rotation_std_rad = 0.002;
  const IncrementStd still = incrementStd(n, Pose2{});
  EXPECT_DOUBLE_EQ(still.translation_m, 0.03);
  EXPECT_DOUBLE_EQ(still.rotation_rad, 0.002);
}

TEST(MotionModel, SampledIncrementMatchesConfiguredMeanAndCovariance) {
  MotionNoise noise;
  noise.alpha1 = 0.1 * 0.1, noise.alpha2 = 0.05 * 0.05, noise.alpha3 = 0.1 * 0.1, noise.alpha4 = 0.2 * 0.2;
  noise.min_translation_std_m = 0.01, noise.min_rotation_std_rad = 0.001;
  const Pose2 u{0.4, 0.1, degToRad(8.0)};
  const IncrementStd s = incrementStd(noise, u);
  const size_t n = 200000;
  // Start yaw 130 deg: the increment is applied in the particle's own body frame.
  const Moments m = sampleIncrements(noise, Pose2{5.0, -2.0, degToRad(130.0)}, u, n, 11);
  // Mean within 5 standard errors.
  EXPECT_NEAR(m.mean.x(), u.x, 5 * s.translation_m / std::sqrt(double(n)));
  EXPECT_NEAR(m.mean.y(), u.y, 5 * s.translation_m / std::sqrt(double(n)));
  EXPECT_NEAR(m.mean.z(), u.yaw, 5 * s.rotation_rad / std::sqrt(double(n)));
  // Variances within 2 % (the standard error of a variance is sqrt(2/n) = 0.3 %), and the
  // components uncorrelated.
  EXPECT_NEAR(m.cov(0, 0) / (s.translation_m * s.translation_m), 1.0, 0.02);
  EXPECT_NEAR(m.cov(1, 1) / (s.translation_m * s.translation_m), 1.0, 0.02);
  EXPECT_NEAR(m.cov(2, 2) / (s.rotation_rad * s.rotation_rad), 1.0, 0.02);
  EXPECT_NEAR(m.cov(0, 1) / (s.translation_m * s.translation_m), 0.0, 0.02);
  EXPECT_NEAR(m.cov(0, 2) / (s.translation_m * s.rotation_rad), 0.0, 0.02);
  EXPECT_NEAR(m.cov(1, 2) / (s.translation_m * s.rotation_rad), 0.0, 0.02);
}

TEST(MotionModel, NoiseFreeIncrementIsExactComposition) {
  MotionNoise noise;
  noise.alpha1 = noise.alpha2 = noise.alpha3 = noise.alpha4 = 0.0;
  noise.min_translation_std_m = noise.min_rotation_std_rad = 0.0;
  ParticleSet p;
  p.resize(3);
  p.setPose(0, {0, 0, 0});
  p.setPose(1, {1, 2, degToRad(90)});
  p.setPose(2, {-3, 4, degToRad(179)});
  PfRng rng(1);
  const Pose2 u{1.0, 0.5, degToRad(3.0)};
  std::vector<Pose2> expected;
  for (size_t i = 0; i < 3; ++i) expected.push_back(p.pose(i) * u);
  predict(noise, u, p, rng);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(p.x[i], expected[i].x, 1e-12);
    EXPECT_NEAR(p.y[i], expected[i].y, 1e-12);
    EXPECT_NEAR(std::sin(p.yaw[i] - expected[i].yaw), 0.0, 1e-12);
    EXPECT_GE(p.yaw[i], -kPi);  // wrapped: 179 + 3 deg becomes -178 deg
    EXPECT_LT(p.yaw[i], kPi);
  }
  EXPECT_NEAR(p.yaw[2], degToRad(-178.0), 1e-12);
}

TEST(MotionModel, SameSeedSameParticles) {
  const MotionNoise noise;
  auto run = [&](uint64_t seed) {
    ParticleSet p;
    p.resize(100);
    PfRng rng(seed);
    for (int k = 0; k < 5; ++k) predict(noise, Pose2{0.1, 0.0, 0.01}, p, rng);
    return p.x;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

}  // namespace
}  // namespace flsim
