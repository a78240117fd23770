#include "flsim/pf/detection_proposal.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace flsim {

bool poseFromDetection(const PfModel& model, int asset, const Vector2& center_px, double angle_rad, double z_m,
                       int root, Pose2& out) {
  const ProjectionModel& pm = model.projection();
  const Spherical polar = pixelToPolar(pm, center_px);
  if (!inFan(pm, polar.range, polar.azimuth) || polar.range <= 0.0) return false;
  const MapAsset& a = model.assets()[size_t(asset)];
  const Vector3 p_A = a.X_MA.translation();
  const Eigen::Matrix3d R_BS = model.mount().linear();
  const Vector3 t_BS = model.mount().translation();

  // 1. Elevation: the map z of p_S(phi) is z + (R_BS p_S)_z + t_BS.z (the vehicle is level).
  const double R = polar.range, th = polar.azimuth;
  const double ca = R_BS(2, 0) * std::cos(th) + R_BS(2, 1) * std::sin(th), cb = R_BS(2, 2);
  const double amp = std::hypot(ca, cb);
  const double q = (p_A.z() - z_m - t_BS.z()) / (R * amp);
  if (!(std::abs(q) <= 1.0)) return false;
  const double phi0 = std::atan2(cb, ca), dphi = std::acos(q);
  const double phi1 = wrapAngle(phi0 + dphi), phi2 = wrapAngle(phi0 - dphi);
  const double phi = std::abs(phi1) <= std::abs(phi2) ? phi1 : phi2;
  const Vector3 p_S = fromSpherical(Spherical{R, th, phi});
  const Vector3 p_B = R_BS * p_S + t_BS;

  // 3. Yaw: image direction d(psi) = cos psi u1 + sin psi u2 + u3, with n . d(psi) = 0.
  const Eigen::Matrix<double, 2, 3> G = projectionJacobian(pm, p_S) * R_BS.transpose();
  const Vector3 e = a.X_MA.linear().col(0);
  const Vector2 u1 = G * Vector3(e.x(), e.y(), 0.0), u2 = G * Vector3(e.y(), -e.x(), 0.0),
                u3 = G * Vector3(0.0, 0.0, e.z());
  const Vector2 n(-std::sin(angle_rad), std::cos(angle_rad));
  const double A = n.dot(u1), B = n.dot(u2), C = n.dot(u3);
  const double h = std::hypot(A, B);
  if (!(h > 1e-12) || std::abs(C) > h) return false;
  const double psi0 = std::atan2(B, A), dpsi = std::acos(-C / h);
  const double psi = wrapAngle(root == 0 ? psi0 + dpsi : psi0 - dpsi);

  // 4. Position.
  const double c = std::cos(psi), s = std::sin(psi);
  out = Pose2{p_A.x() - (c * p_B.x() - s * p_B.y()), p_A.y() - (s * p_B.x() + c * p_B.y()), psi};
  return true;
}

size_t injectFromDetections(const PfModel& model, const std::vector<ObbMeasurement>& detections, double z_m,
                            double fraction, ParticleSet& p, PfRng& rng) {
  // Only detections the map can explain; a class without assets proposes nothing.
  if (fraction <= 0.0) return 0;
  std::vector<const ObbMeasurement*> usable;
  for (const ObbMeasurement& d : detections)
    if (!model.assetsOfClass(d.class_id).empty()) usable.push_back(&d);
  const size_t k = usable.size();
  if (k == 0) return 0;
  const SensorResetParams& sr = model.params().sensor_reset;
  const uint32_t key = rng.batchKey();
  size_t replaced = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const uint32_t m = uint32_t(i);
    if (uniformFromBits(batchBits(key, m, 0)) >= fraction) continue;
    const ObbMeasurement& d = *usable[std::min(k - 1, size_t(uniformFromBits(batchBits(key, m, 1)) * float(k)))];
    const std::vector<int>& assets = model.assetsOfClass(d.class_id);
    const size_t a = std::min(assets.size() - 1, size_t(uniformFromBits(batchBits(key, m, 2)) * float(assets.size())));
    float n0, n1, n2, n3;
    normalPairFromBits(batchBits(key, m, 3), batchBits(key, m, 4), n0, n1);
    normalPairFromBits(batchBits(key, m, 5), batchBits(key, m, 6), n2, n3);
    (void)n3;
    const Vector2 c = d.center_px + sr.center_std_px * Vector2(double(n0), double(n1));
    const double angle = d.angle_rad + sr.angle_std_rad * double(n2);
    const int root = int(batchBits(key, m, 7) & 1u);
    Pose2 pose;
    if (!poseFromDetection(model, assets[a], c, angle, z_m, root, pose)) continue;
    p.x[i] = pose.x;
    p.y[i] = pose.y;
    p.yaw[i] = pose.yaw;
    ++replaced;
  }
  return replaced;
}

}  // namespace flsim
