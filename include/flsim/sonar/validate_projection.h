#pragma once
// Checks the renderer against the projection model: small spheres (point-like targets) are
// rendered one at a time at many (R, theta) across the fan, on the sonar's horizontal plane, and
// the intensity-weighted centroid of each echo in the fan image is compared with the pixel the
// projection model gives for the sphere. A sphere's echo comes from its front cap: for a
// Lambertian sphere of radius r the intensity-weighted mean range is R - 3r/4, which is the
// point projected. (A vertical pole is no point target: its points at elevation phi lie at slant
// range R / cos(phi), so its echo smears to longer range.)
#include <cmath>
#include <vector>

#include "flsim/sonar/projection.h"
#include "flsim/sonar/sonar_config.h"

namespace flsim {

struct ProjectionTarget {
  double range_m{0.0};
  double azimuth_rad{0.0};
  Vector2 expected_px{0.0, 0.0};
  Vector2 measured_px{0.0, 0.0};  // NaN if not seen
  double error_px{0.0};           // NaN if not seen
  long pixels{0};                 // fan pixels whose strongest return is the target
  /// Whether the target was seen: it has fan pixels of its own and an echo within the centroid
  /// window around its projection. One that was not is a failure (counted in `missed`).
  bool seen() const { return !std::isnan(error_px); }
};

struct ProjectionValidation {
  std::vector<ProjectionTarget> targets;
  double median_error_px{0.0};  // over the targets seen (NaN if none was)
  double max_error_px{0.0};     // likewise
  long missed{0};               // targets not seen
};

struct ProjectionValidationOptions {
  int ranges{8};                 // targets along range, from min_range + 1 m to 0.95 max_range
  int azimuths{9};               // targets across +-0.95 FoV/2
  double sphere_radius_m{0.02};  // > 0
  int elevation_rays{256};       // elevation oversampling so a small sphere is always hit
  int subbeam_rays{8};           // azimuth oversampling, likewise
  double window_px{10.0};        // centroid window radius around the expected pixel
};

/// Runs the check for `config` (speckle and noise are switched off: they would move the
/// centroid at random; every other imaging stage stays as configured).
ProjectionValidation validateProjection(const SonarConfig& config, const ProjectionValidationOptions& options = {});

}  // namespace flsim
