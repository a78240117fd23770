// Log-sum-exp normalisation, ESS, systematic resampling (unbiased), KLD and recovery.
#include "flsim/pf/resampling.h"

#include <gtest/gtest.h>

#include "flsim/util/error.h"

#include <cmath>
#include <random>

#include "flsim/sonar/projection.h"

namespace flsim {
namespace {

ParticleSet numbered(size_t n) {
  ParticleSet p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) p.setPose(i, {double(i), -double(i), 0.0});
  return p;
}

TEST(Normalize, LogSumExpWithHugeOffsets) {
  ParticleSet p = numbered(3);
  p.logw = {-1e5, -1e5 + std::log(2.0), -1e5 + std::log(5.0)};
  std::vector<double> w;
  const double log_sum = normalizeLogWeights(p, w);
  EXPECT_NEAR(log_sum, -1e5 + std::log(8.0), 1e-9);
  // (1e-10: the ulp of 1e5 is 1.5e-11, so the offsets themselves carry that error.)
  EXPECT_NEAR(w[0], 1.0 / 8, 1e-10);
  EXPECT_NEAR(w[1], 2.0 / 8, 1e-10);
  EXPECT_NEAR(w[2], 5.0 / 8, 1e-10);
  EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-15);
  EXPECT_NEAR(std::exp(p.logw[2]), 5.0 / 8, 1e-10);
  // Non-finite weights are an error, not a silent NaN.
  p.logw[1] = std::numeric_limits<double>::quiet_NaN();
  p.logw[0] = p.logw[2] = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(normalizeLogWeights(p, w), Error);
}

TEST(Ess, UniformAndDegenerate) {
  EXPECT_NEAR(effectiveSampleSize(std::vector<double>(1000, 1e-3)), 1000.0, 1e-9);
  std::vector<double> one(1000, 0.0);
  one[17] = 1.0;
  EXPECT_NEAR(effectiveSampleSize(one), 1.0, 1e-12);
  // (Built element by element: GCC 12.2 with -march=x86-64-v4 miscompiles the braced list
  // {0.5, 0.5, 0.0, 0.0} into four 0.5s.)
  std::vector<double> two(4, 0.0);
  two[0] = 0.5;
  two[1] = 0.5;
  EXPECT_NEAR(effectiveSampleSize(two), 2.0, 1e-12);
}

TEST(Systematic, CopiesAreFloorOrCeilAndUnbiased) {
  const size_t n = 200;
  std::mt19937_64 gen(21);
  std::exponential_distribution<double> e(1.0);
  std::vector<double> w(n);
  double sum = 0;
  for (double& x : w) sum += (x = std::pow(e(gen), 3.0));  // skewed weights
  for (double& x : w) x /= sum;
  PfRng rng(3);
  const int trials = 20000;
  std::vector<double> mean(n, 0.0);
  std::vector<uint32_t> index;
  for (int t = 0; t < trials; ++t) {
    systematicIndices(w, rng.uniform(), index);
    ASSERT_EQ(index.size(), n);
    std::vector<int> copies(n, 0);
    for (uint32_t i : index) ++copies[i];
    for (size_t i = 0; i < n; ++i) {
      const double expected = double(n) * w[i];
      // Low-variance property: floor or ceil of N w_i (1e-9 for rounding of the cumulative sum).
      ASSERT_GE(copies[i], int(std::floor(expected - 1e-9)));
      ASSERT_LE(copies[i], int(std::ceil(expected + 1e-9)));
      mean[i] += copies[i];
    }
  }
  // Unbiased: the average number of copies is N w_i. The per-trial count is a two-point
  // variable with variance f (1 - f) <= 1/4, f the fractional part: 5 standard errors.
  for (size_t i = 0; i < n; ++i) {
    const double expected = double(n) * w[i];
    const double f = expected - std::floor(expected);
    const double se = std::sqrt(std::max(f * (1 - f), 1e-12) / trials);
    EXPECT_NEAR(mean[i] / trials, expected, 5 * se + 1e-9) << i;
  }
}

TEST(Resample, CopiesPosesAndResetsWeights) {
  ParticleSet p = numbered(4);
  std::vector<double> w(4, 0.0);
  w[1] = 0.75;
  w[3] = 0.25;
  PfParams params;
  params.resample.roughen_xy_m = params.resample.roughen_yaw_rad = 0.0;  // exact copies
  PfRng rng(1);
  ResampleScratch scratch;
  const ResampleResult r = resample(params, w, 0.0, p, rng, scratch);
  EXPECT_EQ(r.particles, 4u);
  EXPECT_EQ(r.injected, 0u);
  int ones = 0, threes = 0;
  for (size_t i = 0; i < 4; ++i) {
    ones += p.x[i] == 1.0;
    threes += p.x[i] == 3.0;
    EXPECT_EQ(p.y[i], -p.x[i]);
    EXPECT_NEAR(p.logw[i], -std::log(4.0), 1e-15);
  }
  EXPECT_EQ(ones, 3);
  EXPECT_EQ(threes, 1);
}

TEST(Resample, RougheningJittersCopiesWithTheConfiguredStd) {
  // One parent with all the weight: every output is a jittered copy of it.
  const size_t n = 50000;
  ParticleSet p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) p.setPose(i, {double(i), 0.0, 0.0});
  std::vector<double> w(n, 0.0);
  w[7] = 1.0;
  p.setPose(7, {3.0, -2.0, kPi - 0.01});  // near the yaw seam: jitter must wrap
  PfParams params;
  params.resample.roughen_xy_m = 0.2;
  params.resample.roughen_yaw_rad = 0.03;
  PfRng rng(8);
  ResampleScratch scratch;
  resample(params, w, 0.0, p, rng, scratch);
  double sx = 0, sy = 0, sxx = 0, syy = 0, syaw = 0, syaw2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - 3.0, dy = p.y[i] + 2.0, da = wrapAngle(p.yaw[i] - (kPi - 0.01));
    ASSERT_GE(p.yaw[i], -kPi);
    ASSERT_LT(p.yaw[i], kPi);
    sx += dx, sy += dy, sxx += dx * dx, syy += dy * dy, syaw += da, syaw2 += da * da;
  }
  EXPECT_NEAR(sx / n, 0.0, 0.005);
  EXPECT_NEAR(sy / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sxx / n), 0.2, 0.004);
  EXPECT_NEAR(std::sqrt(syy / n), 0.2, 0.004);
  EXPECT_NEAR(syaw / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(syaw2 / n), 0.03, 0.0006);
}

TEST(Resample, RecoveryInjectsUniformPosesInTheDisc) {
  PfParams params;
  params.recovery.enabled = true;
  params.recovery.centre_m = Vector2(50000, -20);  // far from the numbered particles
  params.recovery.radius_m = 30;
  const size_t n = 20000;
  ParticleSet p = numbered(n);
  const std::vector<double> w(n, 1.0 / n);
  PfRng rng(2);
  ResampleScratch scratch;
  const ResampleResult r = resample(params, w, 0.25, p, rng, scratch);
  EXPECT_NEAR(double(r.injected) / n, 0.25, 0.015);
  size_t in_disc = 0, inner = 0;
  for (size_t i = 0; i < n; ++i) {
    const double d = std::hypot(p.x[i] - 50000, p.y[i] + 20);
    in_disc += d <= 30.0 + 1e-9;
    inner += d <= 15.0;  // a quarter of the disc's area
  }
  EXPECT_EQ(in_disc, r.injected);  // the numbered particles are all outside the disc
  EXPECT_NEAR(double(inner) / double(r.injected), 0.25, 0.03);
}

TEST(Resample, OrbitMovesKeepTheAssetWhereTheDetectionSawIt) {
  // Every particle at one pose that sees an asset at (12, -3); 30 % are rotated about it.
  const SonarConfig sonar;
  const ProjectionModel pm(sonar);
  Pose3 asset_pose;
  asset_pose.x = 12, asset_pose.y = -3, asset_pose.z = -30, asset_pose.yaw = 0.4;
  const Isometry3 X_MA = asset_pose.toIsometry();
  const Pose2 seen{4.0, -1.0, 0.1};
  const size_t n = 10000;
  ParticleSet p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) p.setPose(i, seen);
  const std::vector<double> w(n, 1.0 / n);
  PfParams params;
  params.orbit.fraction = 0.3;
  params.resample.roughen_xy_m = params.resample.roughen_yaw_rad = 0.0;
  PfRng rng(3);
  ResampleScratch scratch;
  const ResampleResult r = resample(params, w, 0.0, p, rng, scratch, {Vector2(12, -3)});
  EXPECT_NEAR(double(r.orbited) / n, 0.3, 0.015);
  const Obb before = projectObb(seen.toIsometry(-27) * sonar.mountPose(), X_MA, Vector2(4, 2), pm);
  size_t moved = 0;
  double mean_turn = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (p.x[i] == seen.x && p.y[i] == seen.y) continue;
    ++moved;
    const Obb after = projectObb(p.pose(i).toIsometry(-27) * sonar.mountPose(), X_MA, Vector2(4, 2), pm);
    ASSERT_NEAR((after.center - before.center).norm(), 0.0, 1e-9);  // same box centre
    ASSERT_NEAR(std::hypot(p.x[i] - 12, p.y[i] + 3), std::hypot(seen.x - 12, seen.y + 3), 1e-9);
    mean_turn += std::abs(wrapAngle(p.yaw[i] - seen.yaw));
  }
  EXPECT_EQ(moved, r.orbited);
  EXPECT_NEAR(mean_turn / double(moved), kPi / 2, 0.05);  // uniform turn angle: E|phi| = pi / 2
  // No detections this frame: no moves.
  EXPECT_EQ(resample(params, w, 0.0, p, rng, scratch).orbited, 0u);
}

TEST(Kld, BoundGrowsWithOccupiedBins) {
  EXPECT_DOUBLE_EQ(kldBound(1, 0.05, 2.33), 1.0);
  EXPECT_LT(kldBound(10, 0.05, 2.33), kldBound(100, 0.05, 2.33));
  // Fox (2003), Wilson-Hilferty form: 49 / 0.1 * (1 - a + sqrt(a) z)^3 = 750 for 50 bins.
  EXPECT_NEAR(kldBound(50, 0.05, 2.33), 720.0, 80.0);
}

TEST(Kld, ConcentratedCloudNeedsFewerParticles) {
  PfParams params;
  params.kld.enabled = true;
  params.kld.min_particles = 100;
  params.kld.max_particles = 5000;
  const size_t n = 3000;
  std::mt19937_64 gen(4);
  auto cloud = [&](double spread_m) {
    std::normal_distribution<double> d(0.0, spread_m);
    ParticleSet p;
    p.resize(n);
    for (size_t i = 0; i < n; ++i) p.setPose(i, {d(gen), d(gen), wrapAngle(d(gen) * 0.1)});
    return p;
  };
  const std::vector<double> w(n, 1.0 / n);
  ResampleScratch scratch;
  PfRng rng(5);
  ParticleSet tight = cloud(0.2), wide = cloud(20.0);
  const size_t n_tight = resample(params, w, 0.0, tight, rng, scratch).particles;
  const size_t n_wide = resample(params, w, 0.0, wide, rng, scratch).particles;
  EXPECT_EQ(tight.size(), n_tight);
  EXPECT_LT(n_tight, 400u);
  EXPECT_GT(n_wide, 2000u);
  EXPECT_LE(n_wide, 5000u);
  EXPECT_NEAR(std::exp(tight.logw[0]) * double(n_tight), 1.0, 1e-12);
}

}  // namespace
}  // namespace flsim
