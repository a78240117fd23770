// The clustered estimate: the heaviest mode, never an average of distinct modes.
#include "flsim/pf/pose_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace flsim {
namespace {

// Appends n particles from N((x, y, yaw), sd) with log weight logw.
void addCloud(ParticleSet& p, size_t n, const Pose2& c, double sd_m, double sd_yaw, double logw, std::mt19937_64& gen) {
  std::normal_distribution<double> d(0.0, 1.0);
  for (size_t k = 0; k < n; ++k) {
    p.resize(p.size() + 1);
    p.setPose(p.size() - 1, {c.x + sd_m * d(gen), c.y + sd_m * d(gen), wrapAngle(c.yaw + sd_yaw * d(gen))});
    p.logw.back() = logw;
  }
}

TEST(PoseEstimate, PicksTheHeaviestOfTwoSymmetricModes) {
  // The two SAD solutions of a symmetric asset at (10, 5): the pose and its half-turn twin.
  std::mt19937_64 gen(1);
  ParticleSet p;
  const Pose2 a{2.0, 1.0, 0.4}, b{18.0, 9.0, wrapAngle(0.4 + kPi)};
  addCloud(p, 600, a, 0.3, 0.02, 0.0, gen);
  addCloud(p, 600, b, 0.3, 0.02, std::log(0.4 / 0.6), gen);  // 40 % of the weight
  PoseEstimate est;
  EstimateScratch scratch;
  estimatePose(p, EstimateParams{}, scratch, est);
  ASSERT_EQ(est.modes.size(), 2u);
  EXPECT_EQ(est.clusters, 2u);
  EXPECT_NEAR(est.modes[0].weight, 0.6, 1e-9);
  EXPECT_NEAR(est.modes[1].weight, 0.4, 1e-9);
  EXPECT_EQ(est.modes[0].particles, 600u);
  // The estimate is mode a, within the sampling error; the average of the two (10, 5) is far.
  EXPECT_NEAR(est.pose.x, a.x, 0.05);
  EXPECT_NEAR(est.pose.y, a.y, 0.05);
  EXPECT_NEAR(est.pose.yaw, a.yaw, 0.01);
  EXPECT_NEAR(est.modes[1].mean.x, b.x, 0.05);
  EXPECT_NEAR(wrapAngle(est.modes[1].mean.yaw - b.yaw), 0.0, 0.01);
  // Covariance of the heaviest mode: the cloud's 0.3 m and 0.02 rad.
  EXPECT_NEAR(std::sqrt(est.covariance(0, 0)), 0.3, 0.03);
  EXPECT_NEAR(std::sqrt(est.covariance(1, 1)), 0.3, 0.03);
  EXPECT_NEAR(std::sqrt(est.covariance(2, 2)), 0.02, 0.003);
  EXPECT_NEAR(est.covariance(0, 1), 0.0, 0.01);
}

// Modes kilometres apart (cell keys that differ in their high bytes) and particles in any order:
// the clusters, their weights and means are the same, and equal to the order-free truth.
TEST(PoseEstimate, ModesDoNotDependOnParticleOrderOrDistance) {
  std::mt19937_64 gen(5);
  ParticleSet p;
  const Pose2 c[3] = {{-3100.0, 2700.0, 3.1}, {12.0, -8.0, -1.0}, {2900.0, -3050.0, 0.2}};
  addCloud(p, 500, c[0], 0.2, 0.01, 0.0, gen);
  addCloud(p, 300, c[1], 0.2, 0.01, 0.0, gen);
  addCloud(p, 700, c[2], 0.2, 0.01, 0.0, gen);
  PoseEstimate est;
  EstimateScratch scratch;
  estimatePose(p, EstimateParams{}, scratch, est);
  ASSERT_EQ(est.clusters, 3u);
  ASSERT_EQ(est.modes.size(), 3u);
  const int order[3] = {2, 0, 1};  // heaviest first
  for (int k = 0; k < 3; ++k) {
    const Pose2& truth = c[order[k]];
    EXPECT_NEAR(est.modes[size_t(k)].weight, (k == 0 ? 700.0 : k == 1 ? 500.0 : 300.0) / 1500.0, 1e-12);
    EXPECT_NEAR(est.modes[size_t(k)].mean.x, truth.x, 0.05);
    EXPECT_NEAR(est.modes[size_t(k)].mean.y, truth.y, 0.05);
    EXPECT_NEAR(wrapAngle(est.modes[size_t(k)].mean.yaw - truth.yaw), 0.0, 0.01);
  }
  // Reversed particle order: the same clusters with the same sums (to rounding).
  ParticleSet q;
  for (size_t i = p.size(); i-- > 0;) {
    q.resize(q.size() + 1);
    q.setPose(q.size() - 1, {p.x[i], p.y[i], p.yaw[i]});
    q.logw.back() = p.logw[i];
  }
  PoseEstimate rev;
  estimatePose(q, EstimateParams{}, scratch, rev);
  ASSERT_EQ(rev.clusters, 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(rev.modes[k].particles, est.modes[k].particles);
    EXPECT_NEAR(rev.modes[k].mean.x, est.modes[k].mean.x, 1e-9);
    EXPECT_NEAR(rev.modes[k].mean.y, est.modes[k].mean.y, 1e-9);
  }
}

TEST(PoseEstimate, FewerParticlesCanBeTheHeavierMode) {
  std::mt19937_64 gen(2);
  ParticleSet p;
  addCloud(p, 900, {0, 0, 0}, 0.2, 0.02, std::log(0.3 / 900), gen);
  addCloud(p, 100, {30, 0, 1.0}, 0.2, 0.02, std::log(0.7 / 100), gen);
  PoseEstimate est;
  EstimateScratch scratch;
  estimatePose(p, EstimateParams{}, scratch, est);
  EXPECT_NEAR(est.pose.x, 30.0, 0.1);
  EXPECT_NEAR(est.modes[0].weight, 0.7, 1e-9);
}

TEST(PoseEstimate, YawMeanWrapsAroundPi) {
  std::mt19937_64 gen(3);
  ParticleSet p;
  addCloud(p, 1000, {0, 0, kPi - 0.01}, 0.2, 0.05, 0.0, gen);  // straddles +-pi
  PoseEstimate est;
  EstimateScratch scratch;
  estimatePose(p, EstimateParams{}, scratch, est);
  EXPECT_EQ(est.clusters, 1u);  // one cluster across the yaw seam
  EXPECT_NEAR(std::abs(wrapAngle(est.pose.yaw - (kPi - 0.01))), 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(est.covariance(2, 2)), 0.05, 0.005);
}

TEST(PoseEstimate, ModesAreLimitedAndSorted) {
  std::mt19937_64 gen(4);
  ParticleSet p;
  for (int k = 0; k < 12; ++k) addCloud(p, 50, {10.0 * k, 0, 0}, 0.1, 0.01, std::log(1.0 + k), gen);
  EstimateParams params;
  params.max_modes = 5;
  PoseEstimate est;
  EstimateScratch scratch;
  estimatePose(p, params, scratch, est);
  EXPECT_EQ(est.clusters, 12u);
  ASSERT_EQ(est.modes.size(), 5u);
  for (size_t k = 0; k + 1 < est.modes.size(); ++k) EXPECT_GT(est.modes[k].weight, est.modes[k + 1].weight);
  EXPECT_NEAR(est.pose.x, 110.0, 0.1);  // cloud 11 has the largest weight
}

}  // namespace
}  // namespace flsim
