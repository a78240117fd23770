#pragma once
// Ground-truth trajectory generation: a pure, deterministic function of the mission and the
// scene. The vehicle (hover-capable) flies each leg as a path with a speed profile that keeps
// speed, acceleration (tangential and centripetal), yaw rate and yaw acceleration within the
// mission's limits, starting and ending every leg at rest; between legs it turns in place.
//   - inspect: first a transit (facing the direction of travel) to the loop point nearest
//     the vehicle, a turn in place to face the asset, then `laps` loops of a rounded rectangle
//     whose sides lie standoff_m from the asset's footprint (corners: quarter circles of radius
//     corner_radius_m, so no point is closer than the standoff), the yaw pointing at the asset
//     origin throughout; the loop closes where it began.
//   - goto: turn to the target, straight line, stop.
//   - return: goto the start position, then turn to the start yaw.
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/nav/stamped_pose.h"

namespace flsim {

struct Mission;
struct Scene;

/// What the vehicle is doing at a sample.
enum class MotionPhase { kTurn, kTransit, kInspect, kHold };

/// One ground-truth sample. Yaw is continuous (unwrapped): consecutive samples never differ by
/// 2 pi, so differences are true increments; wrap with wrapAngle() to display.
struct TrajectorySample {
  double t_s{0.0};                      // [s] mission time, k / ins_rate_hz
  Pose2 pose;                           // X_MB in the plane [m, m, rad]
  double z{0.0};                        // [m] map z (up) = seabed z + altitude
  Vector2 velocity_body_mps{0.0, 0.0};  // [m/s] surge (x) and sway (y) in the body frame
  double yaw_rate_rad_s{0.0};           // [rad/s]
  double distance_m{0.0};               // [m] horizontal path length travelled since t = 0
  int leg{0};                           // index into Mission::legs
  MotionPhase phase{MotionPhase::kHold};
};

/// A trajectory sampled at a constant period from t = 0 (the mission's INS rate).
struct Trajectory {
  double dt_s{0.05};  // [s] sample period
  std::vector<TrajectorySample> samples;

  double duration() const { return samples.empty() ? 0.0 : samples.back().t_s; }
  double distance() const { return samples.empty() ? 0.0 : samples.back().distance_m; }
};

/// Generates the ground truth of `mission` in `scene` (asset poses and footprints, seabed z).
/// Throws Error naming the leg for an unknown asset or for a path that passes within 1 m of an
/// asset's footprint below the asset's top + 0.5 m (route round it with goto legs). A leg that
/// goes nowhere (goto the current position) takes no time. Deterministic: same input, same
/// output bits.
Trajectory generateTrajectory(const Mission& mission, const Scene& scene);

/// The sample state at time t (linear interpolation between samples, yaw continuous;
/// clamped to the first and last sample). Precondition: non-empty trajectory.
TrajectorySample sampleAt(const Trajectory& trajectory, double t_s);

/// The ground truth as stamped poses (for trajectory files and drift measurement).
std::vector<StampedPose> toStampedPoses(const Trajectory& trajectory);

/// Horizontal distance [m] from point p (map frame) to the rectangle `footprint_m` (x, y
/// extent) centred on `asset` and rotated by its yaw; 0 inside.
double distanceToFootprint(const Vector2& p, const Pose2& asset, const Vector2& footprint_m);

}  // namespace flsim
