#include "flsim/geometry/pose.h"

#include <algorithm>
#include <cmath>

namespace flsim {

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  a -= kPi;
  return a >= kPi ? -kPi : a;  // rounding can land exactly on +pi
}

Isometry3 Pose3::toIsometry() const {
  Isometry3 X = Isometry3::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3::UnitY()) *
                Eigen::AngleAxisd(roll, Vector3::UnitX()))
                   .toRotationMatrix();
  X.translation() = Vector3(x, y, z);
  return X;
}

Pose3 Pose3::fromIsometry(const Isometry3& X) {
  const Eigen::Matrix3d& R = X.linear();
  Pose3 p;
  p.x = X.translation().x();
  p.y = X.translation().y();
  p.z = X.translation().z();
  p.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  p.roll = std::atan2(R(2, 1), R(2, 2));
  p.yaw = std::atan2(R(1, 0), R(0, 0));
  return p;
}

bool Pose3::isFinite() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(roll) && std::isfinite(pitch) &&
         std::isfinite(yaw);
}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, wrapAngle(yaw + o.yaw)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-c * x - s * y, s * x - c * y, wrapAngle(-yaw)};
}

Isometry3 Pose2::toIsometry(double z) const {
  Isometry3 X = Isometry3::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
  X.translation() = Vector3(x, y, z);
  return X;
}

}  // namespace flsim
