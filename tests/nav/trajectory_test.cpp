// Ground-truth trajectories: kinematic limits, inspection geometry (facing the asset, standoff,
// closed loops), goto and return, determinism, and the shipped missions.
#include "flsim/nav/trajectory.h"

#include <gtest/gtest.h>

#include <cstring>

#include "flsim/nav/mission.h"
#include "flsim/sonar/projection.h"
#include "flsim/util/error.h"
#include "nav_test_util.h"

namespace flsim {
namespace {

using test::makeTestMission;
using test::makeTestScene;

Pose2 assetPose(const Scene& scene, const std::string& name) {
  const Pose3& p = scene.assets[scene.assetIndex(name)].spec.pose;
  return {p.x, p.y, p.yaw};
}

// Samples of `leg` in `phase`.
std::vector<TrajectorySample> samplesOf(const Trajectory& t, int leg, MotionPhase phase) {
  std::vector<TrajectorySample> out;
  for (const TrajectorySample& s : t.samples)
    if (s.leg == leg && s.phase == phase) out.push_back(s);
  return out;
}

double bearingError(const TrajectorySample& s, const Pose2& asset) {
  return std::abs(wrapAngle(s.pose.yaw - std::atan2(asset.y - s.pose.y, asset.x - s.pose.x)));
}

TEST(Trajectory, RespectsSpeedAccelerationAndTurnLimits) {
  const Scene scene = makeTestScene();
  Mission m = makeTestMission();
  const Trajectory t = generateTrajectory(m, scene);
  ASSERT_GT(t.samples.size(), 1000u);
  test::expectWithinLimits(t, m);
  const test::KinematicStats k = test::kinematics(t);
  // The limits are used, not just respected: cruise is reached and turns run near the limit.
  EXPECT_GT(k.max_speed, 0.99 * m.cruise_speed_mps);
  EXPECT_GT(k.max_yaw_rate, 0.9 * m.limits.max_turn_rate_rad_s);
  // Tighter limits are respected too.
  m.limits.max_turn_rate_rad_s = degToRad(4.0);
  m.limits.max_accel_mps2 = 0.03;
  m.limits.max_turn_accel_rad_s2 = degToRad(1.0);
  m.cruise_speed_mps = 0.8;
  const Trajectory slow = generateTrajectory(m, scene);
  test::expectWithinLimits(slow, m);
  EXPECT_GT(slow.duration(), t.duration());
}

TEST(Trajectory, SamplesAtTheInsRateFromZero) {
  const Scene scene = makeTestScene();
  Mission m = makeTestMission();
  m.ins_rate_hz = 50.0;
  m.sonar_rate_hz = 10.0;
  const Trajectory t = generateTrajectory(m, scene);
  EXPECT_DOUBLE_EQ(t.dt_s, 0.02);
  for (size_t i = 0; i < t.samples.size(); i += 997) EXPECT_DOUBLE_EQ(t.samples[i].t_s, i * 0.02);
  EXPECT_DOUBLE_EQ(t.samples.front().pose.x, m.start.x);
  EXPECT_DOUBLE_EQ(t.samples.front().pose.yaw, m.start.yaw);
  EXPECT_DOUBLE_EQ(t.samples.front().z, -30.0 + 3.0);  // seabed z + altitude
  EXPECT_EQ(t.samples.front().velocity_body_mps, Vector2::Zero());
  // Distance is monotone and equals the summed path length.
  double path = 0.0;
  for (size_t i = 1; i < t.samples.size(); ++i) {
    ASSERT_GE(t.samples[i].distance_m, t.samples[i - 1].distance_m);
    path += std::hypot(t.samples[i].pose.x - t.samples[i - 1].pose.x, t.samples[i].pose.y - t.samples[i - 1].pose.y);
  }
  EXPECT_NEAR(t.distance(), path, 1e-3 * path);
}

TEST(Trajectory, InspectionFacesTheAssetAndKeepsTheStandoff) {
  const Scene scene = makeTestScene();
  const Mission m = makeTestMission();
  const Trajectory t = generateTrajectory(m, scene);
  for (int leg : {0, 2}) {
    const MissionLeg& L = m.legs[leg];
    const AssetModel& asset = scene.assets[scene.assetIndex(L.asset)];
    const Pose2 X_MA = assetPose(scene, L.asset);
    const std::vector<TrajectorySample> loop = samplesOf(t, leg, MotionPhase::kInspect);
    ASSERT_GT(loop.size(), 500u);
    double worst_bearing = 0.0, min_d = 1e9, max_d = 0.0;
    for (const TrajectorySample& s : loop) {
      worst_bearing = std::max(worst_bearing, bearingError(s, X_MA));
      const double d = distanceToFootprint({s.pose.x, s.pose.y}, X_MA, asset.footprint_m);
      min_d = std::min(min_d, d), max_d = std::max(max_d, d);
    }
    // The yaw points at the asset origin throughout the loop (well inside 10 deg).
    EXPECT_LT(worst_bearing, degToRad(0.1)) << "leg " << leg;
    // Sides at the standoff, corners (radius standoff / 2) a little further out.
    const double r = 0.5 * L.standoff_m;
    EXPECT_NEAR(min_d, L.standoff_m, 1e-3) << "leg " << leg;
    EXPECT_LE(max_d, std::sqrt(2.0) * (L.standoff_m - r) + r + 1e-3) << "leg " << leg;
    EXPECT_GT(max_d, L.standoff_m + 0.5) << "leg " << leg;
    // The vehicle moves sideways while facing the asset: sway dominates on the loop (surge
    // appears where the side runs oblique to the bearing, near the corners).
    double sway = 0.0, surge = 0.0;
    for (const TrajectorySample& s : loop)
      sway += std::abs(s.velocity_body_mps.y()), surge += std::abs(s.velocity_body_mps.x());
    EXPECT_GT(sway, 2.0 * surge);
  }
}

TEST(Trajectory, LoopsCloseWithTheRequestedLapsAndDirection) {
  const Scene scene = makeTestScene();
  const Mission m = makeTestMission();
  const Trajectory t = generateTrajectory(m, scene);
  for (int leg : {0, 2}) {
    const MissionLeg& L = m.legs[leg];
    const AssetModel& asset = scene.assets[scene.assetIndex(L.asset)];
    const std::vector<TrajectorySample> loop = samplesOf(t, leg, MotionPhase::kInspect);
    ASSERT_FALSE(loop.empty());
    // The sample after the loop (first of the next phase) is where the loop closed.
    size_t last = 0;
    for (size_t i = 0; i < t.samples.size(); ++i)
      if (t.samples[i].leg == leg && t.samples[i].phase == MotionPhase::kInspect) last = i;
    const TrajectorySample& end = t.samples[last + 1];
    const TrajectorySample& begin = loop.front();
    EXPECT_LT(std::hypot(end.pose.x - begin.pose.x, end.pose.y - begin.pose.y), 0.01) << "leg " << leg;
    // Facing the centre, a counter-clockwise lap turns the body by +2 pi, clockwise by -2 pi.
    const double sense = L.direction == LoopDirection::kCcw ? 1.0 : -1.0;
    EXPECT_NEAR(end.pose.yaw - begin.pose.yaw, sense * 2.0 * kPi * L.laps, 0.01) << "leg " << leg;
    // Path length = laps x perimeter of the rounded rectangle.
    const double r = 0.5 * L.standoff_m;
    const double cx = 0.5 * asset.footprint_m.x() + L.standoff_m - r,
                 cy = 0.5 * asset.footprint_m.y() + L.standoff_m - r;
    EXPECT_NEAR(end.distance_m - begin.distance_m, L.laps * (4 * cx + 4 * cy + 2 * kPi * r), 0.02) << "leg " << leg;
  }
}

TEST(Trajectory, GotoReachesItsPointFacingTheWayOfTravel) {
  const Scene scene = makeTestScene();
  const Mission m = makeTestMission();
  const Trajectory t = generateTrajectory(m, scene);
  const std::vector<TrajectorySample> transit = samplesOf(t, 1, MotionPhase::kTransit);
  ASSERT_GT(transit.size(), 100u);
  for (const TrajectorySample& s : transit) {
    EXPECT_NEAR(s.velocity_body_mps.y(), 0.0, 1e-9);  // no sway: moving straight ahead
    EXPECT_GE(s.velocity_body_mps.x(), 0.0);
  }
  size_t last = 0;
  for (size_t i = 0; i < t.samples.size(); ++i)
    if (t.samples[i].leg == 1 && t.samples[i].phase == MotionPhase::kTransit) last = i;
  const TrajectorySample& arrived = t.samples[last + 1];
  EXPECT_NEAR(arrived.pose.x, -5.0, 1e-3);
  EXPECT_NEAR(arrived.pose.y, -10.0, 1e-3);
  EXPECT_LT(arrived.velocity_body_mps.norm(), 0.01);
}

TEST(Trajectory, ReturnEndsAtTheStartPoseAtRest) {
  const Scene scene = makeTestScene();
  const Mission m = makeTestMission();
  const Trajectory t = generateTrajectory(m, scene);
  const TrajectorySample& end = t.samples.back();
  EXPECT_NEAR(end.pose.x, m.start.x, 1e-6);
  EXPECT_NEAR(end.pose.y, m.start.y, 1e-6);
  EXPECT_NEAR(wrapAngle(end.pose.yaw - m.start.yaw), 0.0, 1e-9);
  EXPECT_EQ(end.velocity_body_mps, Vector2::Zero());
  EXPECT_EQ(end.yaw_rate_rad_s, 0.0);
  EXPECT_EQ(end.leg, 3);
}

TEST(Trajectory, TurnsInPlaceBetweenLegs) {
  const Scene scene = makeTestScene();
  const Mission m = makeTestMission();
  const Trajectory t = generateTrajectory(m, scene);
  int turns = 0;
  for (const TrajectorySample& s : t.samples)
    if (s.phase == MotionPhase::kTurn) {
      ++turns;
      EXPECT_EQ(s.velocity_body_mps, Vector2::Zero());
    }
  EXPECT_GT(turns, 100);
  // Every primitive starts and ends at rest, so speed is continuous across phase changes.
  for (size_t i = 1; i < t.samples.size(); ++i)
    if (t.samples[i].phase != t.samples[i - 1].phase) {
      EXPECT_LT(t.samples[i].velocity_body_mps.norm(), m.limits.max_accel_mps2 * t.dt_s + 1e-9);
      EXPECT_LT(std::abs(t.samples[i].yaw_rate_rad_s), m.limits.max_turn_accel_rad_s2 * t.dt_s + 1e-9);
    }
}

TEST(Trajectory, IsDeterministic) {
  const Scene scene = makeTestScene();
  const Mission m = makeTestMission();
  const Trajectory a = generateTrajectory(m, scene), b = generateTrajectory(m, scene);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    const TrajectorySample &p = a.samples[i], &q = b.samples[i];
    ASSERT_EQ(std::memcmp(&p.pose, &q.pose, sizeof p.pose), 0) << i;
    ASSERT_EQ(p.velocity_body_mps, q.velocity_body_mps) << i;
    ASSERT_EQ(p.yaw_rate_rad_s, q.yaw_rate_rad_s) << i;
    ASSERT_EQ(p.distance_m, q.distance_m) << i;
  }
}

TEST(Trajectory, SampleAtInterpolates) {
  const Scene scene = makeTestScene();
  const Trajectory t = generateTrajectory(makeTestMission(), scene);
  const size_t i = t.samples.size() / 3;
  const TrajectorySample& a = t.samples[i];
  const TrajectorySample& b = t.samples[i + 1];
  const TrajectorySample mid = sampleAt(t, 0.5 * (a.t_s + b.t_s));
  EXPECT_NEAR(mid.pose.x, 0.5 * (a.pose.x + b.pose.x), 1e-12);
  EXPECT_NEAR(mid.pose.yaw, 0.5 * (a.pose.yaw + b.pose.yaw), 1e-12);
  EXPECT_NEAR(mid.distance_m, 0.5 * (a.distance_m + b.distance_m), 1e-12);
  EXPECT_EQ(sampleAt(t, -1.0).t_s, 0.0);
  EXPECT_EQ(sampleAt(t, 1e9).pose.x, t.samples.back().pose.x);
}

TEST(Trajectory, ZeroLengthLegsTakeNoTime) {
  const Scene scene = makeTestScene();
  Mission m = makeTestMission();
  m.legs = {test::gotoLeg(m.start.x, m.start.y), test::returnLeg()};
  const Trajectory t = generateTrajectory(m, scene);
  EXPECT_EQ(t.samples.size(), 1u);
  EXPECT_EQ(t.distance(), 0.0);
}

TEST(Trajectory, RefusesToFlyThroughAnAsset) {
  const Scene scene = makeTestScene();
  Mission m = makeTestMission();
  // Straight from the start through the box (2 m tall) to its far side, at 1 m altitude.
  m.altitude_m = 1.0;
  m.legs = {test::gotoLeg(25.0, 5.0)};
  m.legs[0].where = "m.yaml: legs[0]";
  try {
    generateTrajectory(m, scene);
    FAIL() << "flew through the box";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("m.yaml: legs[0]: the path passes within 1 m of asset 'box'"), std::string::npos) << what;
  }
  // High enough above it (box top at seabed + 2 m, vehicle at + 3 m), the same leg is fine.
  m.altitude_m = 3.0;
  EXPECT_NO_THROW(generateTrajectory(m, scene));
}

TEST(Trajectory, DistanceToFootprint) {
  const Pose2 A{10.0, 5.0, kPi / 2};  // footprint 4 x 2 rotated: 2 m wide in x, 4 m in y
  EXPECT_DOUBLE_EQ(distanceToFootprint({10.0, 5.0}, A, {4.0, 2.0}), 0.0);
  EXPECT_NEAR(distanceToFootprint({14.0, 5.0}, A, {4.0, 2.0}), 3.0, 1e-12);
  EXPECT_NEAR(distanceToFootprint({10.0, 10.0}, A, {4.0, 2.0}), 3.0, 1e-12);
  EXPECT_NEAR(distanceToFootprint({14.0, 10.0}, A, {4.0, 2.0}), std::hypot(3.0, 3.0), 1e-12);
}

// ---- the shipped missions

class ShippedMission : public ::testing::TestWithParam<int> {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(loadScene(std::string(FLSIM_SOURCE_DIR) + "/scenes/plant.yaml")); }
  static void TearDownTestSuite() { delete scene_; }
  static Scene* scene_;
};
Scene* ShippedMission::scene_ = nullptr;

TEST_P(ShippedMission, IsFlyableAndKeepsTheAssetInTheSonarFan) {
  const Mission m =
      loadMission(std::string(FLSIM_SOURCE_DIR) + "/scenes/mission" + std::to_string(GetParam()) + ".yaml");
  const Scene& scene = *scene_;
  const Trajectory t = generateTrajectory(m, scene);
  test::expectWithinLimits(t, m);
  // A few minutes of mission time at about 0.5 m/s.
  EXPECT_GT(t.duration(), 180.0);
  EXPECT_LT(t.duration(), 600.0);
  EXPECT_NEAR(t.distance() / t.duration(), 0.4, 0.1);
  // It starts some metres away from its first asset.
  const Pose2 first = assetPose(scene, m.legs[0].asset);
  const double d0 = std::hypot(first.x - m.start.x, first.y - m.start.y);
  EXPECT_GT(d0, 10.0);
  EXPECT_LT(d0, 30.0);
  // Never closer than 3 m to any asset's footprint (the goto legs route round them).
  double clearance = 1e9;
  for (const TrajectorySample& s : t.samples)
    for (const AssetModel& a : scene.assets)
      clearance = std::min(
          clearance,
          distanceToFootprint({s.pose.x, s.pose.y}, {a.spec.pose.x, a.spec.pose.y, a.spec.pose.yaw}, a.footprint_m));
  EXPECT_GT(clearance, 3.0);
  // While inspecting, the sonar (default Gemini 720i mount) has the asset in its fan: the
  // point at half the asset's height is within range, azimuth and elevation aperture.
  const SonarConfig sonar;
  const ProjectionModel model(sonar);
  const Isometry3 X_BS = sonar.mountPose();
  for (size_t leg = 0; leg < m.legs.size(); ++leg) {
    if (m.legs[leg].type != LegType::kInspect) continue;
    const AssetModel& asset = scene.assets[scene.assetIndex(m.legs[leg].asset)];
    const Pose2 X_MA = assetPose(scene, asset.spec.name);
    const Vector3 p_M(X_MA.x, X_MA.y, asset.spec.pose.z + 0.5 * asset.mesh.max().z());
    size_t n = 0, seen = 0;
    double worst = 0.0;
    for (const TrajectorySample& s : samplesOf(t, static_cast<int>(leg), MotionPhase::kInspect)) {
      const Isometry3 X_MS = s.pose.toIsometry(s.z) * X_BS;
      ++n;
      seen += inView(model, toSpherical(X_MS.inverse() * p_M)) ? 1 : 0;
      worst = std::max(worst, bearingError(s, X_MA));
    }
    ASSERT_GT(n, 1000u);
    EXPECT_EQ(seen, n) << asset.spec.name;
    EXPECT_LT(worst, degToRad(0.1));  // the heading points at the asset (brief: < 10 deg)
  }
}

INSTANTIATE_TEST_SUITE_P(Missions, ShippedMission, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace flsim
