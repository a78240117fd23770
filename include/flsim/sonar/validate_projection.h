#pragma once
// Checks the renderer against the projection model: thin vertical poles (point-like in the fan
// image, since every elevation maps to one pixel) are rendered one at a time at many (R, theta)
// across the fan, and the intensity-weighted centroid of each pole's echo pixels is compared
// with the pixel the projection model gives for the pole's nearest surface point.
#include <vector>

#include "flsim/sonar/projection.h"
#include "flsim/sonar/sonar_config.h"

namespace flsim {

struct ProjectionTarget {
  double range_m{0.0};
  double azimuth_rad{0.0};
  Vector2 expected_px{0.0, 0.0};
  Vector2 measured_px{0.0, 0.0};
  double error_px{0.0};
  long pixels{0};  // echo pixels of the target (0 = not seen: counts as a failure)
};

struct ProjectionValidation {
  std::vector<ProjectionTarget> targets;
  double median_error_px{0.0};
  double max_error_px{0.0};
  long missed{0};
};

struct ProjectionValidationOptions {
  int ranges{8};          // targets along range, from min_range + 1 m to 0.95 max_range
  int azimuths{9};        // targets across +-0.95 FoV/2
  double pole_radius_m{0.01};
  int subbeam_rays{8};    // azimuth oversampling so a thin pole is always hit
};

/// Runs the check for `config` (speckle and noise are switched off: they would move the
/// centroid at random; every other imaging stage stays as configured).
ProjectionValidation validateProjection(const SonarConfig& config, const ProjectionValidationOptions& options = {});

}  // namespace flsim
