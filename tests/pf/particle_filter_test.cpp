// The whole filter step on a small synthetic loop: a vehicle circling an asset, detections
// from its true pose with detector-like noise.
#include "flsim/pf/particle_filter.h"

#include <gtest/gtest.h>

#include "flsim/util/error.h"

#include <cmath>
#include <random>

#include "flsim/labels/place_region.h"
#include "flsim/pf/particle_init.h"
#include "pf_test_util.h"

namespace flsim {
namespace {

using testing::kVehicleZ;

// The vehicle circles the asset at (0, 0) at 9 m, facing it, 0.1 m per step.
Pose2 circlePose(int k) {
  const double a = 0.1 * k / 9.0;
  return {9.0 * std::cos(a), 9.0 * std::sin(a), wrapAngle(a + kPi)};
}

PfObservation observe(const PfModel& model, const Pose2& truth, std::mt19937_64& gen, bool prec) {
  std::normal_distribution<double> px(0.0, 3.0), ang(0.0, degToRad(4.0));
  const MapAsset& a = model.assets()[0];
  const Isometry3 X_MS = truth.toIsometry(kVehicleZ) * model.mount();
  const Obb obb = projectObb(X_MS, a.X_MA, a.footprint_m, model.projection());
  PfObservation obs;
  obs.z_m = kVehicleZ;
  obs.detections.push_back({0, obb.center + Vector2(px(gen), px(gen)), obb.angle + ang(gen)});
  if (prec) obs.region_class = regionClassId(0, placeRegion(X_MS.translation(), a.X_MA));
  return obs;
}

struct RunResult {
  double final_error_m;
  double final_yaw_error_rad;
  std::vector<double> x;
};

RunResult track(uint64_t seed, int steps, bool prec) {
  const PfModel model = testing::oneAssetModel();
  PfState state(seed);
  // Start 0.8 m and 4 deg off, as a tracking run with a poor prior would.
  Pose2 start = circlePose(0);
  initTracking(state.particles, 1500, Pose2{start.x + 0.6, start.y - 0.5, start.yaw + degToRad(4.0)}, 1.0, kPi / 20,
               state.rng);
  std::mt19937_64 gen(seed * 7 + 1);
  PoseEstimate est;
  for (int k = 1; k <= steps; ++k) {
    const Pose2 inc = circlePose(k - 1).inverse() * circlePose(k);
    updateFilter(model, state, inc, observe(model, circlePose(k), gen, prec));
  }
  estimateFilter(model, state, est);
  const Pose2 truth = circlePose(steps);
  return {std::hypot(est.pose.x - truth.x, est.pose.y - truth.y), std::abs(wrapAngle(est.pose.yaw - truth.yaw)),
          state.particles.x};
}

TEST(ParticleFilter, TrackingConvergesOnSyntheticDetections) {
  const RunResult r = track(1, 150, true);
  EXPECT_LT(r.final_error_m, 0.35);
  EXPECT_LT(r.final_yaw_error_rad, degToRad(2.0));
}

TEST(ParticleFilter, SameSeedSameBits) {
  const RunResult a = track(3, 30, true), b = track(3, 30, true), c = track(4, 30, true);
  EXPECT_EQ(a.x, b.x);
  EXPECT_NE(a.x, c.x);
}

TEST(ParticleFilter, ResamplesOnlyWhenEssDrops) {
  PfParams params;
  params.sad.eta = 0.003;  // a sharp likelihood, independent of the tuned default
  const PfModel model = testing::oneAssetModel(params);
  PfState state(2);
  initTracking(state.particles, 1000, circlePose(0), 3.0, kPi / 20, state.rng);
  // No observation: weights stay uniform, ESS = N, no resampling.
  const PfUpdateStats quiet = updateFilter(model, state, Pose2{0.1, 0, 0}, PfObservation{});
  EXPECT_FALSE(quiet.resampled);
  EXPECT_NEAR(quiet.ess, 1000.0, 1e-6);
  EXPECT_TRUE(std::isnan(quiet.log_mean_likelihood));
  // A sharp detection: ESS collapses below N/2 and the set is resampled to uniform weights.
  std::mt19937_64 gen(1);
  const PfUpdateStats seen = updateFilter(model, state, Pose2{0.1, 0, 0}, observe(model, circlePose(1), gen, false));
  EXPECT_EQ(seen.detections_used, 1);
  EXPECT_LT(seen.ess, 500.0);
  EXPECT_TRUE(seen.resampled);
  EXPECT_TRUE(std::isfinite(seen.log_mean_likelihood));
  for (double lw : state.particles.logw) ASSERT_NEAR(lw, -std::log(1000.0), 1e-12);
}

TEST(ParticleFilter, RecoveryInjectsWhenTheLikelihoodCollapses) {
  PfParams params;
  params.recovery.enabled = true;
  params.recovery.centre_m = Vector2(0, 0);
  params.recovery.radius_m = 30.0;
  params.resample.ess_threshold = 1.0;
  params.sad.eta = 0.003;
  const SonarConfig sonar;
  const PfModel model({testing::mapAsset("m", testing::assetPose(0, 0, 20), 6, 4, 0)}, ProjectionModel(sonar),
                      sonar.mountPose(), params);
  PfState state(9);
  std::mt19937_64 gen(2);
  // Converge on the truth first: the averages settle at a high likelihood.
  initTracking(state.particles, 1000, circlePose(0), 0.5, 0.05, state.rng);
  for (int k = 1; k <= 40; ++k)
    updateFilter(model, state, circlePose(k - 1).inverse() * circlePose(k), observe(model, circlePose(k), gen, false));
  // Kidnap: the vehicle jumps to a pose that sees the asset 15 m away, 30 deg to port; the
  // odometry says nothing.
  const Pose2 kidnapped = testing::vehicleSeeing(Vector2(0, 0), 15.0, 100.0, 30.0);
  size_t injected = 0;
  double max_p = 0.0;
  for (int k = 0; k < 20; ++k) {
    const PfUpdateStats s = updateFilter(model, state, Pose2{}, observe(model, kidnapped, gen, false));
    injected += s.injected;
    max_p = std::max(max_p, s.inject_probability);
  }
  // The first update after the kidnap drops the likelihood by orders of magnitude: w_fast
  // follows with rate alpha_fast = 0.1, w_slow hardly moves, so ~10 % of the particles are
  // replaced. Then both averages restart (as in AMCL) at the new, low level.
  EXPECT_GT(max_p, 0.05);
  EXPECT_GT(injected, 40u);
  // Without recovery nothing is ever injected.
  PfState plain(9);
  const PfModel no_recovery = testing::oneAssetModel();
  initTracking(plain.particles, 1000, circlePose(0), 0.5, 0.05, plain.rng);
  const PfUpdateStats s = updateFilter(no_recovery, plain, Pose2{}, observe(no_recovery, kidnapped, gen, false), true);
  EXPECT_EQ(s.injected, 0u);
  EXPECT_EQ(s.inject_probability, 0.0);
}

TEST(ParticleFilter, RejectsAnEmptySetAndBadParameters) {
  const PfModel model = testing::oneAssetModel();
  PfState state;
  EXPECT_THROW(updateFilter(model, state, Pose2{}, PfObservation{}), Error);
  PfParams bad;
  bad.prec.alpha = 0.5;
  try {
    testing::oneAssetModel(bad);
    FAIL() << "alpha <= 1 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pf.prec.alpha"), std::string::npos) << e.what();
  }
  bad = PfParams{};
  bad.sad.eta = std::nan("");
  EXPECT_THROW(testing::oneAssetModel(bad), Error);
  bad = PfParams{};
  bad.resample.ess_threshold = 1.5;
  EXPECT_THROW(testing::oneAssetModel(bad), Error);
}

}  // namespace
}  // namespace flsim
