// SAD (Algorithm 1, Eq. 5-6) and PRec (Algorithm 2) observation models and the fast SE(2)
// projection they run on.
#include "flsim/pf/observation.h"

#include <gtest/gtest.h>

#include "flsim/util/error.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "flsim/labels/place_region.h"
#include "flsim/pf/resampling.h"
#include "flsim/pf/se2_projection.h"
#include "pf_test_util.h"

namespace flsim {
namespace {

using testing::assetPose;
using testing::kVehicleZ;
using testing::mapAsset;
using testing::sonarPose;
using testing::vehicleSeeing;

ObbMeasurement measure(const Obb& obb, int class_id) {
  return {class_id, obb.center, obb.angle};
}

Obb trueObb(const PfModel& model, size_t j, const Pose2& vehicle, double z = kVehicleZ) {
  const MapAsset& a = model.assets()[j];
  return projectObb(sonarPose(model, vehicle, z), a.X_MA, a.footprint_m, model.projection());
}

TEST(Se2Projection, MatchesProjectObbTo1e9) {
  const SonarConfig sonar;
  // A level asset and one tilted on uneven seabed (roll 3, pitch -2 deg).
  const PfModel model(
      {mapAsset("a", assetPose(2, -1, 20), 6, 4, 0), mapAsset("b", assetPose(-4, 6, -70, 3, -2), 3, 3, 1)},
      ProjectionModel(sonar), sonar.mountPose(), PfParams{});
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> pos(-25, 25), yaw(-kPi, kPi), z(-29.5, -24.0);
  int in_view = 0;
  for (int k = 0; k < 20000; ++k) {
    const Pose2 v{pos(gen), pos(gen), yaw(gen)};
    const double zz = z(gen);
    for (size_t j = 0; j < 2; ++j) {
      const Obb ref = trueObb(model, j, v, zz);
      const Se2Projection fast = projectAssetSe2(model.projection(), model.se2Mount(), model.se2Assets()[j], v.x, v.y,
                                                 zz, std::cos(v.yaw), std::sin(v.yaw));
      ASSERT_NEAR(fast.u, ref.center.x(), 1e-9);
      ASSERT_NEAR(fast.v, ref.center.y(), 1e-9);
      // Same direction modulo pi.
      ASSERT_NEAR(std::sin(std::atan2(fast.dv, fast.du) - ref.angle), 0.0, 1e-9);
      ASSERT_EQ(fast.in_view, ref.in_view)
          << "range " << ref.centre_polar.range << " azimuth " << ref.centre_polar.azimuth;
      in_view += fast.in_view;
    }
  }
  EXPECT_GT(in_view, 2000);  // the comparison covered in-view cases, not only the trivial ones
}

TEST(Sad, FastLoopEqualsReferenceDistance) {
  const PfModel model = testing::oneAssetModel();
  const Pose2 truth = vehicleSeeing(Vector2(0, 0), 10.0, 35.0, 5.0);
  ObbMeasurement det = measure(trueObb(model, 0, truth), 0);
  det.center_px += Vector2(3.0, -2.0);
  det.angle_rad += degToRad(4.0);
  const double eta = model.params().sad.eta;
  const double out = sadOutOfViewDistance(model.projection(), det, eta);
  std::mt19937_64 gen(2);
  std::normal_distribution<double> d(0.0, 2.0), dyaw(0.0, 0.5);
  ParticleSet p;
  p.resize(5000);
  for (size_t i = 0; i < p.size(); ++i)
    p.setPose(i, {truth.x + d(gen), truth.y + d(gen), wrapAngle(truth.yaw + dyaw(gen))});
  ObservationScratch scratch;
  ASSERT_EQ(observeSad(model, {det}, kVehicleZ, p, scratch), 1);
  int outside = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Obb ref = trueObb(model, 0, p.pose(i));
    ASSERT_NEAR(-p.logw[i], sadDistance(ref, det, eta, out), 1e-9);
    outside += !ref.in_view;
  }
  EXPECT_GT(outside, 50);  // the out-of-view rule was exercised too
}

TEST(Sad, OutOfViewDistanceUsesTheNearestFanEdge) {
  const PfModel model = testing::oneAssetModel();
  const ProjectionModel& pm = model.projection();
  // Brute force: the fan outline sampled every 1 mm / 0.001 deg.
  auto bruteEdge = [&](const Vector2& c) {
    double best = 1e300;
    for (int k = 0; k <= 20000; ++k) {
      const double r = pm.min_range + (pm.max_range - pm.min_range) * k / 20000.0;
      const double th = -pm.half_fov + 2 * pm.half_fov * k / 20000.0;
      for (const Vector2& e : {polarToPixel(pm, r, -pm.half_fov), polarToPixel(pm, r, pm.half_fov),
                               polarToPixel(pm, pm.max_range, th), polarToPixel(pm, pm.min_range, th)})
        best = std::min(best, (e - c).norm());
    }
    return best;
  };
  const double eta = 0.003;
  for (const auto& [range, bearing_deg] :
       std::vector<std::pair<double, double>>{{10.0, 0.0}, {19.5, 0.0}, {5.0, 40.0}, {15.0, -55.0}, {1.0, 10.0}}) {
    const ObbMeasurement det{0, polarToPixel(pm, range, degToRad(bearing_deg)), 0.0};
    const double d_edge = std::sqrt((sadOutOfViewDistance(pm, det, eta) - 1.0) / eta);
    const double brute = bruteEdge(det.center_px);
    // Never closer than the true boundary; within 1 px of it (the arcs are taken radially).
    EXPECT_GE(d_edge, brute - 0.02) << range << " m, " << bearing_deg << " deg";
    EXPECT_LE(d_edge, brute + 1.0) << range << " m, " << bearing_deg << " deg";
  }
  // Near the far arc straight ahead the penalty is small: half a metre of range.
  const ObbMeasurement far{0, polarToPixel(pm, 19.5, 0.0), 0.0};
  EXPECT_NEAR(sadOutOfViewDistance(pm, far, eta), eta * std::pow(0.5 * pm.beta_v, 2) + 1.0, 1e-9);
  // A particle looking away gets exactly that penalty.
  const Pose2 truth = vehicleSeeing(Vector2(0, 0), 10.0, 0.0, 0.0);
  const ObbMeasurement det = measure(trueObb(model, 0, truth), 0);
  ParticleSet p;
  p.resize(2);
  p.setPose(0, truth);
  p.setPose(1, {truth.x, truth.y, wrapAngle(truth.yaw + kPi)});
  ObservationScratch scratch;
  observeSad(model, {det}, kVehicleZ, p, scratch);
  EXPECT_NEAR(p.logw[0], 0.0, 1e-9);
  EXPECT_NEAR(-p.logw[1], sadOutOfViewDistance(pm, det, model.params().sad.eta), 1e-12);
}

TEST(Sad, WeightsPeakAtTheTruePose) {
  const PfModel model = testing::oneAssetModel();  // manifold, 6 x 4 m
  const Pose2 truth = vehicleSeeing(Vector2(0, 0), 9.0, 60.0, -15.0);
  const ObbMeasurement det = measure(trueObb(model, 0, truth), 0);
  ParticleSet p;
  // +-2 m in steps of 0.25 m and +-12 deg in steps of 1.5 deg; the truth is a grid point.
  for (int ix = -8; ix <= 8; ++ix)
    for (int iy = -8; iy <= 8; ++iy)
      for (int it = -8; it <= 8; ++it) {
        p.resize(p.size() + 1);
        p.setPose(p.size() - 1, {truth.x + 0.25 * ix, truth.y + 0.25 * iy, truth.yaw + degToRad(1.5 * it)});
      }
  ObservationScratch scratch;
  observeSad(model, {det}, kVehicleZ, p, scratch);
  const size_t best = size_t(std::max_element(p.logw.begin(), p.logw.end()) - p.logw.begin());
  EXPECT_NEAR(p.x[best], truth.x, 1e-9);
  EXPECT_NEAR(p.y[best], truth.y, 1e-9);
  EXPECT_NEAR(p.yaw[best], truth.yaw, 1e-9);
  EXPECT_NEAR(p.logw[best], 0.0, 1e-9);
  // Moving 1 m toward the asset costs more than moving 0.25 m (the likelihood is peaked).
  auto at = [&](int ix, int iy, int it) { return p.logw[size_t(((ix + 8) * 17 + (iy + 8)) * 17 + (it + 8))]; };
  EXPECT_LT(at(4, 0, 0), at(1, 0, 0));
  EXPECT_LT(at(1, 0, 0), 0.0);
  EXPECT_LT(at(0, 0, 8), at(0, 0, 2));
}

TEST(Sad, SymmetricAssetKeepsTheMirroredTwin) {
  // The protection cover is symmetric under a half turn: seen from the pose rotated by pi
  // about its origin, it projects to the same box (same centre, angle + pi).
  const SonarConfig sonar;
  const PfModel model({mapAsset("cover", assetPose(10, 5, 50), 5.0, 4.6, 0)}, ProjectionModel(sonar), sonar.mountPose(),
                      PfParams{});
  const Pose2 truth = vehicleSeeing(Vector2(10, 5), 8.0, -30.0, 10.0);
  const Pose2 twin{2 * 10 - truth.x, 2 * 5 - truth.y, wrapAngle(truth.yaw + kPi)};
  const ObbMeasurement det = measure(trueObb(model, 0, truth), 0);
  // Every pose on a 1 m grid over 40 m x 40 m with 10 deg yaw steps, plus the two poses.
  ParticleSet p;
  for (int ix = -20; ix <= 20; ++ix)
    for (int iy = -20; iy <= 20; ++iy)
      for (int it = 0; it < 36; ++it) {
        p.resize(p.size() + 1);
        p.setPose(p.size() - 1, {10.0 + ix + 0.5, 5.0 + iy + 0.5, wrapAngle(degToRad(10.0 * it) + 0.05)});
      }
  const size_t n_grid = p.size();
  p.resize(n_grid + 2);
  p.setPose(n_grid, truth);
  p.setPose(n_grid + 1, twin);
  ObservationScratch scratch;
  observeSad(model, {det}, testing::kVehicleZ, p, scratch);
  EXPECT_NEAR(p.logw[n_grid], 0.0, 1e-9);
  EXPECT_NEAR(p.logw[n_grid + 1], 0.0, 1e-9);  // the twin scores as well as the truth
  // Every grid pose near neither is clearly worse: the likelihood has exactly two peaks.
  for (size_t i = 0; i < n_grid; ++i) {
    const double dt = std::hypot(p.x[i] - truth.x, p.y[i] - truth.y);
    const double dm = std::hypot(p.x[i] - twin.x, p.y[i] - twin.y);
    if (dt > 3.0 && dm > 3.0) {
      ASSERT_LT(p.logw[i], -0.5) << p.x[i] << " " << p.y[i] << " " << p.yaw[i];
    }
  }
  // And an asymmetric footprint seen from the twin pose is no different for SAD (the |sin| is
  // pi-periodic by design), but PRec tells them apart: the twin is in the opposite region.
  const int region = placeRegion(sonarPose(model, truth).translation(), model.assets()[0].X_MA);
  EXPECT_TRUE(particleInRegion(model, truth.x, truth.y, truth.yaw, regionClassId(0, region)));
  EXPECT_FALSE(particleInRegion(model, twin.x, twin.y, twin.yaw, regionClassId(0, region)));
  EXPECT_TRUE(particleInRegion(model, twin.x, twin.y, twin.yaw, regionClassId(0, (region + 2) % 4)));
}

TEST(Sad, SharedClassTakesTheBestCandidate) {
  const SonarConfig sonar;
  // Two assets of class 3, 40 m apart.
  const PfModel model({mapAsset("a", assetPose(0, 0, 0), 4, 2, 3), mapAsset("b", assetPose(40, 0, 0), 4, 2, 3)},
                      ProjectionModel(sonar), sonar.mountPose(), PfParams{});
  const Pose2 near_b = vehicleSeeing(Vector2(40, 0), 10.0, 20.0, 0.0);
  const ObbMeasurement det = measure(trueObb(model, 1, near_b), 3);
  // The same view of asset a: shifted by -40 m.
  const Pose2 near_a{near_b.x - 40.0, near_b.y, near_b.yaw};
  ParticleSet p;
  p.resize(3);
  p.setPose(0, near_b);
  p.setPose(1, near_a);
  p.setPose(2, {near_b.x - 20.0, near_b.y, near_b.yaw});  // sees neither
  ObservationScratch scratch;
  EXPECT_EQ(observeSad(model, {det}, kVehicleZ, p, scratch), 1);
  EXPECT_NEAR(p.logw[0], 0.0, 1e-9);
  EXPECT_NEAR(p.logw[1], 0.0, 1e-9);
  EXPECT_LT(p.logw[2], -1.0);
  // A class no asset has is ignored.
  EXPECT_EQ(observeSad(model, {ObbMeasurement{7, Vector2(200, 200), 0.0}}, kVehicleZ, p, scratch), 0);
}

TEST(Prec, BoostsOnlyTheRecognisedRegion) {
  const SonarConfig sonar;
  const PfModel model({mapAsset("a", assetPose(0, 0, 30), 6, 4, 0), mapAsset("b", assetPose(30, 0, 0), 3, 3, 1)},
                      ProjectionModel(sonar), sonar.mountPose(), PfParams{});
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> pos(-30, 30), yaw(-kPi, kPi);
  ParticleSet p;
  p.resize(20000);
  for (size_t i = 0; i < p.size(); ++i) p.setPose(i, {pos(gen), pos(gen), yaw(gen)});
  ObservationScratch scratch;
  const int cls = regionClassId(0, 2);  // asset a, its -x side
  ASSERT_TRUE(observePrec(model, cls, p, scratch));
  const double log_alpha = std::log(model.params().prec.alpha);
  int boosted = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    // The reference: labels' inRegion on the particle's sonar position.
    const Vector3 s = p.pose(i).toIsometry(0.0) * model.mount().translation();
    const bool in = inRegion(s.x(), s.y(), model.assets()[0].X_MA, 2, sonar.max_range_m);
    ASSERT_EQ(p.logw[i], in ? log_alpha : 0.0) << i;
    boosted += in;
  }
  // Region 2 within 20 m covers a quarter of a 20 m disc: ~ (pi 400 / 4) / 3600 of the square.
  EXPECT_NEAR(boosted / 20000.0, kPi * 400.0 / 4.0 / 3600.0, 0.01);
  // None changes nothing; a class naming a missing asset is an error.
  const auto before = p.logw;
  EXPECT_FALSE(observePrec(model, kNoneClass, p, scratch));
  EXPECT_EQ(p.logw, before);
  EXPECT_THROW(observePrec(model, regionClassId(5, 0), p, scratch), Error);
}

TEST(LogWeights, ParticlesFarOffDoNotUnderflow) {
  const PfModel model = testing::oneAssetModel();
  const Pose2 truth = vehicleSeeing(Vector2(0, 0), 10.0, 0.0, 0.0);
  const ObbMeasurement det = measure(trueObb(model, 0, truth), 0);
  // Every particle is about 100 m from the truth; particle k is (100 + k) m off.
  ParticleSet p;
  p.resize(50);
  // Prior log weights differ by 1 between neighbours (an earlier history).
  for (size_t k = 0; k < p.size(); ++k) {
    p.setPose(k, {truth.x + 100.0 + double(k), truth.y, truth.yaw});
    p.logw[k] = -double(k);
  }
  ObservationScratch scratch;
  for (int frame = 0; frame < 2000; ++frame) observeSad(model, {det}, kVehicleZ, p, scratch);
  // In the linear domain every weight is exactly zero...
  for (double lw : p.logw) ASSERT_EQ(std::exp(lw), 0.0);
  // ...in the log domain the set normalises and all particles keep a finite weight.
  std::vector<double> w;
  const double log_sum = normalizeLogWeights(p, w);
  EXPECT_TRUE(std::isfinite(log_sum));
  EXPECT_LT(log_sum, -1e4);
  double sum = 0.0;
  for (double x : w) {
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // All are out of view, equally (un)likely: the prior ratios survive 2000 frames.
  for (size_t k = 0; k + 1 < w.size(); ++k) ASSERT_NEAR(w[k] / w[k + 1], std::exp(1.0), 1e-9);
}

}  // namespace
}  // namespace flsim
