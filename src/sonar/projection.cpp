#include "flsim/sonar/projection.h"

#include <algorithm>
#include <cmath>

namespace flsim {

ProjectionModel::ProjectionModel(const SonarConfig& c)
    : beta_u(c.image_width_px / (2.0 * c.max_range_m * std::sin(c.horizontal_fov_rad / 2))),
      beta_v(c.image_height_px / c.max_range_m),
      width(c.image_width_px),
      height(c.image_height_px),
      max_range(c.max_range_m),
      min_range(c.min_range_m),
      half_fov(c.horizontal_fov_rad / 2),
      half_aperture(c.vertical_aperture_rad / 2) {}

Spherical toSpherical(const Vector3& p) {
  Spherical s;
  s.range = p.norm();
  s.azimuth = std::atan2(p.y(), p.x());
  s.elevation = std::atan2(p.z(), std::hypot(p.x(), p.y()));
  return s;
}

Vector3 fromSpherical(const Spherical& s) {
  const double c = std::cos(s.elevation);
  return {s.range * c * std::cos(s.azimuth), s.range * c * std::sin(s.azimuth), s.range * std::sin(s.elevation)};
}

Vector2 polarToPixel(const ProjectionModel& m, double range, double azimuth) {
  return {m.width / 2 - m.beta_u * range * std::sin(azimuth), m.beta_v * (m.max_range - range * std::cos(azimuth))};
}

Vector2 projectPoint(const ProjectionModel& m, const Vector3& p) {
  // R sin(theta) = y R / rho and R cos(theta) = x R / rho with rho = |(x, y)|: no trig needed.
  const double rho = std::hypot(p.x(), p.y());
  if (rho <= 0.0) return {m.width / 2, m.beta_v * m.max_range};
  const double g = p.norm() / rho;
  return {m.width / 2 - m.beta_u * p.y() * g, m.beta_v * (m.max_range - p.x() * g)};
}

Spherical pixelToPolar(const ProjectionModel& m, const Vector2& uv) {
  const double lateral = (m.width / 2 - uv.x()) / m.beta_u;  // R sin(theta)
  const double forward = m.max_range - uv.y() / m.beta_v;    // R cos(theta)
  Spherical s;
  s.range = std::hypot(lateral, forward);
  s.azimuth = std::atan2(lateral, forward);
  return s;
}

bool inFan(const ProjectionModel& m, double range, double azimuth) {
  return range >= m.min_range && range <= m.max_range && std::abs(azimuth) <= m.half_fov;
}

bool inView(const ProjectionModel& m, const Spherical& s) {
  return inFan(m, s.range, s.azimuth) && std::abs(s.elevation) <= m.half_aperture;
}

Eigen::Matrix<double, 2, 3> projectionJacobian(const ProjectionModel& m, const Vector3& p) {
  // u = W/2 - beta_u y g, v = beta_v (R_max - x g), g = R / rho.
  const double x = p.x(), y = p.y(), z = p.z();
  const double rho2 = x * x + y * y, rho = std::sqrt(rho2), R = p.norm();
  Eigen::Matrix<double, 2, 3> J = Eigen::Matrix<double, 2, 3>::Zero();
  if (rho <= 1e-12 || R <= 1e-12) return J;
  const double g = R / rho;
  // dg/dp = p / (R rho) - R (x, y, 0) / rho^3
  const Vector3 dg = p / (R * rho) - Vector3(x, y, 0.0) * (R / (rho2 * rho));
  (void)z;
  J.row(0) = -m.beta_u * (y * dg.transpose() + Eigen::RowVector3d(0.0, g, 0.0));
  J.row(1) = -m.beta_v * (x * dg.transpose() + Eigen::RowVector3d(g, 0.0, 0.0));
  return J;
}

void Obb::updateCorners() {
  const Vector2 e1(std::cos(angle), std::sin(angle)), e2(-std::sin(angle), std::cos(angle));
  const Vector2 a = e1 * (size.x() / 2), b = e2 * (size.y() / 2);
  corners = {center + a + b, center - a + b, center - a - b, center + a - b};
}

Obb projectObb(const Isometry3& X_MS, const Isometry3& X_MA, const Vector2& footprint_m, const ProjectionModel& model) {
  const Isometry3 X_SA = X_MS.inverse(Eigen::Isometry) * X_MA;
  const Vector3 p = X_SA.translation();
  Obb obb;
  obb.centre_polar = toSpherical(p);
  obb.in_view = inFan(model, obb.centre_polar.range, obb.centre_polar.azimuth);
  obb.center = projectPoint(model, p);
  const Eigen::Matrix<double, 2, 3> J = projectionJacobian(model, p);
  const Vector2 ax = J * X_SA.linear().col(0);  // image direction of the asset's x axis
  double angle = std::atan2(ax.y(), ax.x());
  // Modulo pi into [-pi/2, pi/2): the box is the same after a half turn.
  if (angle >= kPi / 2) angle -= kPi;
  if (angle < -kPi / 2) angle += kPi;
  obb.angle = angle;
  // Size: the rectangle along the projected x axis, centred on the projected origin, that
  // encloses the four projected footprint corners. With beta_u != beta_v (and the fan's
  // curvature) the footprint projects to a skewed quadrilateral, so the sides are not simply
  // |J a_x| L and |J a_y| W.
  const Vector2 e1(std::cos(angle), std::sin(angle)), e2(-e1.y(), e1.x());
  double half_w = 0.0, half_h = 0.0;
  for (int c = 0; c < 4; ++c) {
    const Vector3 corner_A((c & 1 ? 0.5 : -0.5) * footprint_m.x(), (c & 2 ? 0.5 : -0.5) * footprint_m.y(), 0.0);
    const Vector2 d = projectPoint(model, X_SA * corner_A) - obb.center;
    half_w = std::max(half_w, std::abs(d.dot(e1)));
    half_h = std::max(half_h, std::abs(d.dot(e2)));
  }
  obb.size = Vector2(2.0 * half_w, 2.0 * half_h);
  obb.updateCorners();
  return obb;
}

}  // namespace flsim
