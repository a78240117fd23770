#pragma once
// Small models built in code for the pf tests: one or two assets on a seabed at z = -30 m, the
// default Gemini 720i sonar mounted as in SonarConfig, and a vehicle 3 m above the seabed.
#include <vector>

#include "flsim/pf/pf_model.h"
#include "flsim/sonar/projection.h"
#include "flsim/sonar/sonar_config.h"

namespace flsim::testing {

constexpr double kSeabedZ = -30.0;
constexpr double kVehicleZ = kSeabedZ + 3.0;

inline Isometry3 assetPose(double x, double y, double yaw_deg, double roll_deg = 0.0, double pitch_deg = 0.0) {
  Pose3 p;
  p.x = x, p.y = y, p.z = kSeabedZ, p.yaw = degToRad(yaw_deg), p.roll = degToRad(roll_deg),
  p.pitch = degToRad(pitch_deg);
  return p.toIsometry();
}

inline MapAsset mapAsset(const std::string& name, const Isometry3& X_MA, double lx, double ly, int class_id) {
  MapAsset a;
  a.name = name;
  a.X_MA = X_MA;
  a.footprint_m = Vector2(lx, ly);
  a.class_id = class_id;
  return a;
}

inline PfModel oneAssetModel(PfParams params = {}) {
  const SonarConfig sonar;
  return PfModel({mapAsset("manifold", assetPose(0, 0, 20), 6.0, 4.0, 0)}, ProjectionModel(sonar), sonar.mountPose(),
                 params);
}

/// The vehicle pose from which the asset origin is `range` m ahead (horizontally) at bearing
/// `bearing_deg` (port positive) for a vehicle heading `yaw_deg`.
inline Pose2 vehicleSeeing(const Vector2& asset, double range, double yaw_deg, double bearing_deg) {
  const double yaw = degToRad(yaw_deg), b = yaw + degToRad(bearing_deg);
  return {asset.x() - range * std::cos(b), asset.y() - range * std::sin(b), yaw};
}

/// X_MS of a vehicle pose.
inline Isometry3 sonarPose(const PfModel& model, const Pose2& vehicle, double z = kVehicleZ) {
  return vehicle.toIsometry(z) * model.mount();
}

}  // namespace flsim::testing
