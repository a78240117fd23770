#pragma once
// Pose types. Transforms are named by their frames: X_MB is the pose of body B in map M, so
// X_MS = X_MB * X_BS reads correctly. Rotations follow ROS REP 103: R = Rz(yaw) Ry(pitch)
// Rx(roll), x forward, y left, z up.
#include <Eigen/Geometry>
#include <string>

namespace flsim {

using Isometry3 = Eigen::Isometry3d;
using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr double degToRad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double radToDeg(double rad) {
  return rad * 180.0 / kPi;
}

/// Wraps an angle to [-pi, pi).
double wrapAngle(double angle_rad);

/// A 6-DoF pose as the numbers users read and write (metres, radians).
struct Pose3 {
  double x{0.0};      // [m]
  double y{0.0};      // [m]
  double z{0.0};      // [m]
  double roll{0.0};   // [rad]
  double pitch{0.0};  // [rad]
  double yaw{0.0};    // [rad]

  /// The rigid transform this pose describes.
  Isometry3 toIsometry() const;
  /// The pose of a rigid transform (ZYX Euler angles; pitch in [-pi/2, pi/2]).
  static Pose3 fromIsometry(const Isometry3& X);
  /// True when every component is finite.
  bool isFinite() const;
};

/// An SE(2) pose: the vehicle state the particle filter estimates.
struct Pose2 {
  double x{0.0};    // [m]
  double y{0.0};    // [m]
  double yaw{0.0};  // [rad]

  /// this * other (other expressed in this frame).
  Pose2 operator*(const Pose2& other) const;
  Pose2 inverse() const;
  /// Lifts to SE(3) at height z with zero roll and pitch.
  Isometry3 toIsometry(double z) const;
};

}  // namespace flsim
