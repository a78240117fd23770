#pragma once
// The FLS projection model (paper Eq. 1-4 with the corrections of DESIGN.md):
//   R = |p|, theta = atan2(y, x) (port positive), phi = atan2(z, sqrt(x^2 + y^2));
//   u = W/2 - beta_u R sin(theta),  v = beta_v (R_max - R cos(theta)),
//   beta_u = W / (2 R_max sin(FoV/2)),  beta_v = H / R_max.
// Pixel coordinates are continuous: pixel (i, j) covers [i, i+1) x [j, j+1), so its centre is
// (i + 0.5, j + 0.5). Every function here is allocation-free; labels and the particle filter
// call the same projectObb.
#include <array>

#include "flsim/geometry/pose.h"
#include "flsim/sonar/sonar_config.h"

namespace flsim {

struct Spherical {
  double range{0.0};      // [m]
  double azimuth{0.0};    // [rad] theta, positive to port
  double elevation{0.0};  // [rad] phi, positive up
};

/// The numbers of the projection, precomputed from a SonarConfig (trivially copyable).
struct ProjectionModel {
  double beta_u{0.0};         // [px/m] Eq. 4
  double beta_v{0.0};         // [px/m] H / R_max
  double width{0.0};          // [px]
  double height{0.0};         // [px]
  double max_range{0.0};      // [m]
  double min_range{0.0};      // [m]
  double half_fov{0.0};       // [rad]
  double half_aperture{0.0};  // [rad]

  ProjectionModel() = default;
  explicit ProjectionModel(const SonarConfig& config);
};

/// Cartesian point in the sonar frame S to spherical coordinates (Eq. 2, corrected).
Spherical toSpherical(const Vector3& p_S);
/// Spherical coordinates to a point in S (Eq. 1).
Vector3 fromSpherical(const Spherical& s);
/// (R, theta) to a fan pixel; the elevation is lost.
Vector2 polarToPixel(const ProjectionModel& m, double range, double azimuth);
/// A point in S to its fan pixel.
Vector2 projectPoint(const ProjectionModel& m, const Vector3& p_S);
/// Fan pixel to (R, theta); the inverse of polarToPixel for any pixel.
Spherical pixelToPolar(const ProjectionModel& m, const Vector2& uv);
/// R_min <= R <= R_max, |theta| <= FoV/2, |phi| <= aperture/2.
bool inView(const ProjectionModel& m, const Spherical& s);
/// True when (R, theta) lies in the fan (any elevation).
bool inFan(const ProjectionModel& m, double range, double azimuth);

/// An oriented box in fan pixels.
struct Obb {
  Vector2 center{0.0, 0.0};        // [px] (u, v)
  double angle{0.0};               // [rad] direction of the box's first side in the image, [-pi/2, pi/2)
  Vector2 size{0.0, 0.0};          // [px] (w along angle, h across)
  std::array<Vector2, 4> corners;  // cyclic order
  Spherical centre_polar;          // the asset origin in S
  bool in_view{false};             // the asset origin is inside the fan (range and azimuth)

  /// Recomputes corners from center, angle and size.
  void updateCorners();
};

/// The OBB of an asset from its pose (DESIGN.md "OBB from pose"): centre = projection of the
/// asset origin in S (X_SA = X_MS^-1 X_MA); angle = image direction of the asset's x axis,
/// modulo pi; size = the smallest rectangle along that direction, centred on the projected
/// origin, enclosing the four projected corners of the footprint (x, y extents in the asset
/// frame, at the origin's height). Allocation-free.
Obb projectObb(const Isometry3& X_MS, const Isometry3& X_MA, const Vector2& footprint_m, const ProjectionModel& model);

/// The 2 x 3 Jacobian d(u, v)/d(p_S) of projectPoint at p_S.
Eigen::Matrix<double, 2, 3> projectionJacobian(const ProjectionModel& m, const Vector3& p_S);

}  // namespace flsim
