#pragma once
// The sonar model: a multibeam forward-looking sonar, Tritech Gemini 720i by default (the
// sensor of the paper in ../shared/seed). Plain structs with a default and a unit on every
// field; validate() names the first impossible field and never clamps.
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"

namespace flsim {

enum class SpeckleModel { kOff, kExponential, kRayleigh };
enum class SpeckleMode { kScatterer, kFrame };
enum class BearingSpacing { kUniform, kSine };

/// Image formation switches and parameters. Each stage can be turned off to study it alone.
struct SonarImaging {
  // Echo strength: reflectivity x incidence term. Off: reflectivity alone.
  bool incidence{true};
  // Elevation beam pattern weighting the elevation rays: a uniform aperture's sinc^2 (-3 dB at
  // the aperture edge) on transmit and on receive, sinc^4 two-way. Off: uniform weights.
  bool elevation_pattern{true};
  // Two-way spreading (1/R^2 per ray once the footprint area R^2 dOmega is counted) and
  // absorption exp(-2 alpha R).
  bool spreading_loss{true};
  // Time-varied gain: multiplies each range bin by (R / 1 m)^tvg_spreading_exponent and undoes
  // absorption, as the sensor's receiver does. Noise is added before it, as in hardware.
  bool tvg{true};
  double tvg_spreading_exponent{3.0};  // [-] 3 = "30 log R", the usual seabed setting
  // Spread each ray's echo over the range extent of its footprint on the surface (removes the
  // range stripes a finite number of elevation rays leaves on a grazed seabed).
  bool footprint_spreading{true};
  double max_footprint_m{2.0};         // [m] cap on one ray's range extent on the seabed
  double max_asset_footprint_m{0.25};  // [m] the same on assets (grazed faces of small parts)
  // Azimuth beam pattern: Gaussian main lobe of this two-way -3 dB width, plus a side-lobe
  // floor at sidelobe_db spread over +-sidelobe_beams beams (the arcs bright targets draw).
  bool azimuth_leakage{true};
  double azimuth_beamwidth_rad{degToRad(1.0)};  // [rad]
  double sidelobe_db{-32.0};                    // [dB] relative to the main lobe peak
  int sidelobe_beams{48};                       // [beams] half width of the floor
  // Multiplicative speckle, tied to the scatterer (a hash of its position on a cell grid) so a
  // static scene keeps its speckle and it decorrelates as the sonar moves; or new every frame.
  SpeckleModel speckle{SpeckleModel::kExponential};
  SpeckleMode speckle_mode{SpeckleMode::kScatterer};
  double speckle_cell_m{0.04};  // [m] scatterer grid cell
  // Additive receiver noise: exponential intensity with this mean, before TVG [dB re unit].
  bool noise{true};
  double noise_db{-72.0};
  // Display: 8-bit value = 255 * clamp((10 log10 I + gain_db + dynamic_range_db) /
  // dynamic_range_db, 0, 1)^gamma.
  double gain_db{-6.0};           // [dB]
  double dynamic_range_db{40.0};  // [dB] > 0
  double gamma{1.0};              // [-] > 0
};

/// Multibeam FLS parameters (Gemini 720i defaults, DESIGN.md).
struct SonarConfig {
  double max_range_m{20.0};                      // [m]
  double min_range_m{0.2};                       // [m]
  double horizontal_fov_rad{degToRad(120.0)};    // [rad], < pi
  double vertical_aperture_rad{degToRad(20.0)};  // [rad], < pi/2
  int num_beams{512};
  int elevation_rays{64};  // rays across the vertical aperture per beam
  int subbeam_rays{1};     // azimuth rays per beam (across one beam spacing)
  BearingSpacing bearing_spacing{BearingSpacing::kUniform};
  std::vector<double> bearings_rad;         // explicit beam bearings (ascending); empty = spacing rule
  double range_resolution_m{20.0 / 512.0};  // [m] range bin size
  double frequency_hz{720e3};               // [Hz]
  // Mount X_BS: offset [m] and orientation; tilt is downward positive (pitch about +y).
  Vector3 mount_offset_m{0.5, 0.0, 0.0};
  double mount_tilt_rad{degToRad(10.0)};
  double mount_yaw_rad{0.0};
  double mount_roll_rad{0.0};
  int image_width_px{440};
  int image_height_px{512};
  SonarImaging imaging;

  /// Throws Error("<where>.<field>: ...") for the first impossible value.
  void validate(const std::string& where = "sonar") const;
  /// The beam bearings [rad], ascending (starboard, negative, first).
  std::vector<double> bearings() const;
  /// Number of range bins covering [0, max_range_m).
  int numRangeBins() const;
  /// X_BS, the sonar frame in the body frame.
  Isometry3 mountPose() const;
  /// Rays cast per frame.
  long raysPerFrame() const { return long(num_beams) * elevation_rays * subbeam_rays; }
};

}  // namespace flsim
