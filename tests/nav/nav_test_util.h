#pragma once
// Shared fixtures of the nav tests: a tiny scene built in code, a mission over it, and a checker
// of the kinematic limits every generated trajectory must respect.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "flsim/nav/mission.h"
#include "flsim/nav/trajectory.h"
#include "flsim/scene/scene.h"

namespace flsim::test {

/// Two box assets: "box" 4 m x 2 m at (10, 5) yawed 30 deg, "post" 1 m x 1 m at (-20, 0).
inline Scene makeTestScene() {
  Scene scene;
  scene.description.seabed.depth_m = 30.0;
  AssetSpec box;
  box.name = "box";
  box.pose.x = 10.0, box.pose.y = 5.0, box.pose.z = -30.0, box.pose.yaw = degToRad(30.0);  // on the seabed
  addAsset(scene, box, makeBoxMesh(4.0, 2.0, 2.0), Material{});
  AssetSpec post;
  post.name = "post";
  post.pose.x = -20.0, post.pose.y = 0.0, post.pose.z = -30.0;
  addAsset(scene, post, makeBoxMesh(1.0, 1.0, 3.0), Material{});
  return scene;
}

inline MissionLeg inspectLeg(const std::string& asset, double standoff, int laps, LoopDirection dir) {
  MissionLeg leg;
  leg.type = LegType::kInspect;
  leg.asset = asset;
  leg.standoff_m = standoff;
  leg.laps = laps;
  leg.direction = dir;
  return leg;
}

inline MissionLeg gotoLeg(double x, double y) {
  MissionLeg leg;
  leg.type = LegType::kGoto;
  leg.target_m = Vector2(x, y);
  return leg;
}

inline MissionLeg returnLeg() {
  MissionLeg leg;
  leg.type = LegType::kReturn;
  return leg;
}

/// Start 15 m west of "box", inspect it counter-clockwise, go to (-5, -10), inspect "post"
/// clockwise twice, return.
inline Mission makeTestMission() {
  Mission m;
  m.scene_path = "in-memory";
  m.start = Pose2{-5.0, 5.0, degToRad(-120.0)};
  m.cruise_speed_mps = 0.5;
  m.ins_rate_hz = 20.0;
  m.sonar_rate_hz = 5.0;
  m.altitude_m = 3.0;
  m.legs = {inspectLeg("box", 6.0, 1, LoopDirection::kCcw), gotoLeg(-5.0, -10.0),
            inspectLeg("post", 5.0, 2, LoopDirection::kCw), returnLeg()};
  return m;
}

inline Vector2 worldVelocity(const TrajectorySample& s) {
  const double c = std::cos(s.pose.yaw), sn = std::sin(s.pose.yaw);
  return {c * s.velocity_body_mps.x() - sn * s.velocity_body_mps.y(),
          sn * s.velocity_body_mps.x() + c * s.velocity_body_mps.y()};
}

/// Worst values seen along a trajectory (finite differences between consecutive samples).
struct KinematicStats {
  double max_speed{0.0}, max_yaw_rate{0.0}, max_accel{0.0}, max_yaw_accel{0.0};
  double max_step{0.0}, max_yaw_step{0.0};
  double max_velocity_mismatch{0.0};  // |displacement / dt - mean velocity| [m/s]
};

inline KinematicStats kinematics(const Trajectory& t) {
  KinematicStats k;
  const double dt = t.dt_s;
  for (size_t i = 0; i < t.samples.size(); ++i) {
    const TrajectorySample& s = t.samples[i];
    k.max_speed = std::max(k.max_speed, s.velocity_body_mps.norm());
    k.max_yaw_rate = std::max(k.max_yaw_rate, std::abs(s.yaw_rate_rad_s));
    if (i == 0) continue;
    const TrajectorySample& p = t.samples[i - 1];
    k.max_accel = std::max(k.max_accel, (worldVelocity(s) - worldVelocity(p)).norm() / dt);
    k.max_yaw_accel = std::max(k.max_yaw_accel, std::abs(s.yaw_rate_rad_s - p.yaw_rate_rad_s) / dt);
    const Vector2 step(s.pose.x - p.pose.x, s.pose.y - p.pose.y);
    k.max_step = std::max(k.max_step, step.norm());
    k.max_yaw_step = std::max(k.max_yaw_step, std::abs(s.pose.yaw - p.pose.yaw));
    const Vector2 mean_v = 0.5 * (worldVelocity(s) + worldVelocity(p));
    k.max_velocity_mismatch = std::max(k.max_velocity_mismatch, (step / dt - mean_v).norm());
  }
  return k;
}

/// Asserts every limit of `m` on `t`, with a 1 % allowance for finite differencing.
inline void expectWithinLimits(const Trajectory& t, const Mission& m) {
  const KinematicStats k = kinematics(t);
  const MotionLimits& L = m.limits;
  EXPECT_LE(k.max_speed, m.cruise_speed_mps + 1e-9);
  EXPECT_LE(k.max_yaw_rate, L.max_turn_rate_rad_s);
  EXPECT_LE(k.max_accel, 1.01 * L.max_accel_mps2);
  EXPECT_LE(k.max_yaw_accel, 1.01 * L.max_turn_accel_rad_s2);
  // No jumps: a sample never moves further than the speed limit allows, yaw is continuous.
  EXPECT_LE(k.max_step, L.max_speed_mps * t.dt_s);
  EXPECT_LE(k.max_yaw_step, L.max_turn_rate_rad_s * t.dt_s);
  // Velocities are the derivative of the poses (the INS integrates them).
  EXPECT_LT(k.max_velocity_mismatch, 2e-3);
}

}  // namespace flsim::test
