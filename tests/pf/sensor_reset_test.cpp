// Beyond the paper: poses from a detection (the inverse of projectObb), the sensor-resetting
// injection that uses it, and the outlier cap of the SAD distance.
#include "flsim/pf/detection_proposal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flsim/labels/place_region.h"
#include "flsim/pf/particle_filter.h"
#include "flsim/pf/particle_init.h"
#include "pf_test_util.h"

namespace flsim {
namespace {

using testing::assetPose;
using testing::kVehicleZ;
using testing::mapAsset;
using testing::sonarPose;

Obb obbFrom(const PfModel& model, size_t j, const Pose2& v, double z = kVehicleZ) {
  const MapAsset& a = model.assets()[j];
  return projectObb(sonarPose(model, v, z), a.X_MA, a.footprint_m, model.projection());
}

double poseDistance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y) + std::abs(wrapAngle(a.yaw - b.yaw));
}

TEST(DetectionProposal, OneRootIsTheTruePoseAndBothExplainTheBox) {
  const SonarConfig sonar;
  // A level asset and one tilted on uneven seabed (roll 3, pitch -2 deg): the closed form
  // handles the asset's z axis component too.
  const PfModel model(
      {mapAsset("a", assetPose(2, -1, 20), 6, 4, 0), mapAsset("b", assetPose(-4, 6, -70, 3, -2), 3, 3, 1)},
      ProjectionModel(sonar), sonar.mountPose(), PfParams{});
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> pos(-25, 25), yaw(-kPi, kPi), z(-29.0, -24.0);
  int checked = 0;
  for (int k = 0; k < 20000 && checked < 3000; ++k) {
    const Pose2 v{pos(gen), pos(gen), yaw(gen)};
    const double zz = z(gen);
    for (size_t j = 0; j < 2; ++j) {
      const Obb obb = obbFrom(model, j, v, zz);
      // Seen by the sonar: in the fan and within the vertical aperture (an elevation outside
      // it has a twin inside that the inverse prefers).
      if (!obb.in_view || std::abs(obb.centre_polar.elevation) > model.projection().half_aperture) continue;
      Pose2 r[2];
      ASSERT_TRUE(poseFromDetection(model, int(j), obb.center, obb.angle, zz, 0, r[0]));
      ASSERT_TRUE(poseFromDetection(model, int(j), obb.center, obb.angle, zz, 1, r[1]));
      EXPECT_LT(std::min(poseDistance(r[0], v), poseDistance(r[1], v)), 1e-7);
      for (const Pose2& p : r) {
        const Obb back = obbFrom(model, j, p, zz);
        ASSERT_NEAR((back.center - obb.center).norm(), 0.0, 1e-6);
        ASSERT_NEAR(std::sin(back.angle - obb.angle), 0.0, 1e-9);
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 3000);
}

TEST(DetectionProposal, ForALevelAssetTheOtherRootIsTheMirroredTwin) {
  const PfModel model = testing::oneAssetModel();  // level manifold at the origin
  const Pose2 v = testing::vehicleSeeing(Vector2(0, 0), 12.0, 35.0, -20.0);
  const Obb obb = obbFrom(model, 0, v);
  ASSERT_TRUE(obb.in_view);
  Pose2 r0, r1;
  ASSERT_TRUE(poseFromDetection(model, 0, obb.center, obb.angle, kVehicleZ, 0, r0));
  ASSERT_TRUE(poseFromDetection(model, 0, obb.center, obb.angle, kVehicleZ, 1, r1));
  const Pose2& twin = poseDistance(r0, v) < poseDistance(r1, v) ? r1 : r0;
  // Rotated by pi about the asset origin: position reflected through it, yaw + pi.
  EXPECT_NEAR(twin.x, -v.x, 1e-7);
  EXPECT_NEAR(twin.y, -v.y, 1e-7);
  EXPECT_NEAR(std::abs(wrapAngle(twin.yaw - v.yaw)), kPi, 1e-9);
}

TEST(DetectionProposal, RejectsBoxesNoPoseExplains) {
  const PfModel model = testing::oneAssetModel();
  Pose2 out;
  const ProjectionModel& pm = model.projection();
  // Left of the fan's side edge, and above the apex (beyond R_max).
  EXPECT_FALSE(poseFromDetection(model, 0, Vector2(2.0, pm.height - 2.0), 0.3, kVehicleZ, 0, out));
  EXPECT_FALSE(poseFromDetection(model, 0, Vector2(pm.width / 2, -50.0), 0.3, kVehicleZ, 0, out));
  // A box 2 m from the sonar seen from 20 m above the asset: no elevation reaches it.
  EXPECT_FALSE(poseFromDetection(model, 0, polarToPixel(pm, 2.0, 0.0), 0.3, kVehicleZ + 20.0, 0, out));
}

// A vehicle hovering 12 m from the asset, facing it, and the exact box it sees.
struct Hover {
  PfModel model = testing::oneAssetModel(robust());
  Pose2 truth = testing::vehicleSeeing(Vector2(0, 0), 12.0, 60.0, 10.0);
  PfObservation obs;
  static PfParams robust() {
    PfParams p;
    p.sensor_reset.enabled = true;
    p.sad.outlier_distance = 3.0;
    return p;
  }
  Hover() {
    const Obb obb = obbFrom(model, 0, truth);
    obs.z_m = kVehicleZ;
    obs.detections.push_back({0, obb.center, obb.angle});
  }
  // Share of the particles within 2.5 m and 15 deg of the pose or its twin. A hovering
  // vehicle's posterior is wide along the circle of rotations about the asset: SAD's angle
  // term is all that selects along it (a 5 deg rotation costs |sin 5 deg| = 0.09 per update).
  double shareNear(const ParticleSet& p, bool twin) const {
    const Pose2 t = twin ? Pose2{-truth.x, -truth.y, wrapAngle(truth.yaw + kPi)} : truth;
    size_t n = 0;
    for (size_t i = 0; i < p.size(); ++i)
      n += std::hypot(p.x[i] - t.x, p.y[i] - t.y) < 2.5 && std::abs(wrapAngle(p.yaw[i] - t.yaw)) < degToRad(15.0);
    return double(n) / double(p.size());
  }
};

TEST(SensorReset, PutsALostCloudOnThePosesThatExplainTheDetection) {
  Hover h;
  PfState state(3);
  initLocalization(state.particles, 3000, Vector2(0, 0), 100.0, state.rng);
  size_t injected = 0;
  for (int k = 0; k < 10; ++k) injected += updateFilter(h.model, state, Pose2{}, h.obs).reset_injected;
  // s falls below 0.75 after 3 unexplained updates; then up to 30 % per update are drawn from
  // the box, split between the pose and its twin, which SAD cannot tell apart, until the cloud
  // explains the box.
  EXPECT_GT(injected, 200u);
  const double near = h.shareNear(state.particles, false), twin = h.shareNear(state.particles, true);
  EXPECT_GT(near + twin, 0.8);
  EXPECT_GT(near, 0.05);
  EXPECT_GT(twin, 0.05);
  // Explained now: s recovers above the threshold and injection stops.
  for (int k = 0; k < 30; ++k) updateFilter(h.model, state, Pose2{}, h.obs);
  EXPECT_EQ(updateFilter(h.model, state, Pose2{}, h.obs).reset_injected, 0u);
  EXPECT_GT(state.reset_explained, 0.75);
}

TEST(SensorReset, PrecDisagreementResetsAFilterOnTheTwin) {
  Hover h;
  PfState state(4);
  const Pose2 twin{-h.truth.x, -h.truth.y, wrapAngle(h.truth.yaw + kPi)};
  initTracking(state.particles, 1500, twin, 0.2, 0.01, state.rng);  // confidently wrong
  const MapAsset& a = h.model.assets()[0];
  PfObservation obs = h.obs;
  obs.region_class = regionClassId(0, placeRegion(sonarPose(h.model, h.truth).translation(), a.X_MA));
  size_t injected = 0;
  for (int k = 0; k < 30; ++k) injected += updateFilter(h.model, state, Pose2{}, obs).reset_injected;
  EXPECT_GT(injected, 100u);
  EXPECT_GT(h.shareNear(state.particles, false), 0.7);
  // SAD alone explains the twin perfectly: nothing to reset.
  PfState sad_only(4);
  initTracking(sad_only.particles, 1500, twin, 0.2, 0.01, sad_only.rng);
  for (int k = 0; k < 30; ++k) EXPECT_EQ(updateFilter(h.model, sad_only, Pose2{}, h.obs).reset_injected, 0u);
}

TEST(SensorReset, ATrackingFilterAndIsolatedFalsePositivesInjectNothing) {
  Hover h;
  PfState state(5);
  initTracking(state.particles, 1500, h.truth, 0.3, 0.02, state.rng);
  std::mt19937_64 gen(1);
  std::normal_distribution<double> px(0.0, 3.0), ang(0.0, degToRad(4.0));
  // A false positive in the middle of the fan, away from the asset's box.
  const ProjectionModel& pm = h.model.projection();
  const ObbMeasurement fp{0, polarToPixel(pm, 4.0, degToRad(-40.0)), 1.0};
  size_t injected = 0;
  for (int k = 0; k < 200; ++k) {
    PfObservation o = h.obs;
    o.detections[0].center_px += Vector2(px(gen), px(gen));
    o.detections[0].angle_rad += ang(gen);
    if (k % 20 == 10) o.detections = {fp};                      // alone in its frame
    if (k % 20 == 15) o.detections.push_back(fp);               // beside the true box
    if (k % 50 == 30) o.detections = {fp}, o.region_class = 0;  // ...
    injected += updateFilter(h.model, state, Pose2{}, o).reset_injected;
  }
  EXPECT_EQ(injected, 0u);
  EXPECT_GT(h.shareNear(state.particles, false), 0.8);
}

TEST(SadOutlierCap, BoundsWhatAFalsePositiveCostsAndIsOffByDefault) {
  PfParams capped;
  capped.sad.outlier_distance = 3.0;
  const PfModel paper = testing::oneAssetModel(), robust = testing::oneAssetModel(capped);
  const ProjectionModel& pm = paper.projection();
  const std::vector<ObbMeasurement> fp{{0, polarToPixel(pm, 10.0, 0.0), 0.4}};
  PfState a(1), b(1);
  initLocalization(a.particles, 2000, Vector2(0, 0), 40.0, a.rng);
  b.particles = a.particles;
  observeSad(paper, fp, kVehicleZ, a.particles, a.observation_scratch);
  observeSad(robust, fp, kVehicleZ, b.particles, b.observation_scratch);
  const double lw0 = -std::log(2000.0);
  double worst_paper = 0.0;
  for (size_t i = 0; i < a.particles.size(); ++i) {
    const double dp = lw0 - a.particles.logw[i], dr = lw0 - b.particles.logw[i];
    ASSERT_LE(dr, 3.0 + 1e-12);
    ASSERT_NEAR(dr, std::min(dp, 3.0), 1e-12);
    worst_paper = std::max(worst_paper, dp);
  }
  // Mid-fan, ~250 px from the nearest edge: the paper's out-of-view distance is eta d^2 + 1.
  EXPECT_GT(worst_paper, 30.0);
  EXPECT_EQ(PfParams{}.sad.outlier_distance, 0.0);
  EXPECT_TRUE(std::isinf(PfParams{}.sad.cap()));
}

TEST(SensorReset, SameSeedSameBits) {
  Hover h;
  auto run = [&](uint64_t seed) {
    PfState s(seed);
    initLocalization(s.particles, 1000, Vector2(0, 0), 50.0, s.rng);
    for (int k = 0; k < 10; ++k) updateFilter(h.model, s, Pose2{0.05, 0, 0.001}, h.obs);
    return s.particles.x;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

}  // namespace
}  // namespace flsim
