#include "flsim/sonar/sonar_config.h"

#include <cmath>

#include "flsim/util/error.h"

namespace flsim {
namespace {

void check(bool ok, const std::string& where, const std::string& field, const std::string& rule, double value) {
  if (!ok) throw Error(where + "." + field + ": " + rule + ", got " + formatNumber(value));
}

}  // namespace

void SonarConfig::validate(const std::string& w) const {
  check(std::isfinite(max_range_m) && max_range_m > 0.0 && max_range_m <= 1000.0, w, "max_range_m",
        "must be in (0, 1000]", max_range_m);
  check(std::isfinite(min_range_m) && min_range_m >= 0.0, w, "min_range_m", "must be >= 0", min_range_m);
  check(min_range_m < max_range_m, w, "min_range_m", "must be < max_range_m (" + formatNumber(max_range_m) + ")",
        min_range_m);
  check(std::isfinite(horizontal_fov_rad) && horizontal_fov_rad > 0.0 && horizontal_fov_rad < kPi, w,
        "horizontal_fov_deg", "must be in (0, 180)", radToDeg(horizontal_fov_rad));
  check(std::isfinite(vertical_aperture_rad) && vertical_aperture_rad > 0.0 && vertical_aperture_rad < kPi / 2, w,
        "vertical_aperture_deg", "must be in (0, 90)", radToDeg(vertical_aperture_rad));
  check(num_beams >= 1 && num_beams <= 4096, w, "num_beams", "must be in [1, 4096]", num_beams);
  check(elevation_rays >= 1 && elevation_rays <= 4096, w, "elevation_rays", "must be in [1, 4096]", elevation_rays);
  check(subbeam_rays >= 1 && subbeam_rays <= 64, w, "subbeam_rays", "must be in [1, 64]", subbeam_rays);
  check(raysPerFrame() <= 16'777'216, w, "elevation_rays", "beams x elevation x sub-beam rays must be <= 2^24",
        double(raysPerFrame()));
  if (!bearings_rad.empty()) {
    check(int(bearings_rad.size()) == num_beams, w, "bearings_deg",
          "needs one bearing per beam (" + std::to_string(num_beams) + ")", double(bearings_rad.size()));
    for (size_t i = 0; i < bearings_rad.size(); ++i) {
      const double b = bearings_rad[i];
      check(std::isfinite(b) && std::abs(b) <= horizontal_fov_rad / 2 + 1e-9, w,
            "bearings_deg[" + std::to_string(i) + "]", "must lie within +-fov/2", radToDeg(b));
      check(i == 0 || b > bearings_rad[i - 1], w, "bearings_deg[" + std::to_string(i) + "]",
            "must be strictly ascending", radToDeg(b));
    }
    // The beams must fill the fan: each edge beam within one beam spacing of its side of the FoV
    // (generated bearings lie half a spacing in). The remap gives a pixel the beams bracketing it,
    // so past a narrower table the edge beams would be stretched across the rest of the fan.
    const size_t n = bearings_rad.size();
    if (n >= 2) {
      const double half = horizontal_fov_rad / 2, first = bearings_rad[0], last = bearings_rad[n - 1];
      if (first + half > bearings_rad[1] - first + 1e-9 || half - last > last - bearings_rad[n - 2] + 1e-9)
        throw Error(w + ".bearings_deg: must span horizontal_fov_deg (" + formatNumber(radToDeg(horizontal_fov_rad)) +
                    "), its first and last beams within one beam spacing of -fov/2 and +fov/2, got [" +
                    formatNumber(radToDeg(first)) + " .. " + formatNumber(radToDeg(last)) + "]");
    }
  }
  check(std::isfinite(range_resolution_m) && range_resolution_m > 0.0, w, "range_resolution_m", "must be > 0",
        range_resolution_m);
  check(max_range_m / range_resolution_m <= 16384.0, w, "range_resolution_m", "gives more than 16384 range bins",
        range_resolution_m);
  check(std::isfinite(frequency_hz) && frequency_hz >= 1e3 && frequency_hz <= 1e7, w, "frequency_hz",
        "must be in [1e3, 1e7]", frequency_hz);
  for (int i = 0; i < 3; ++i)
    check(std::isfinite(mount_offset_m[i]) && std::abs(mount_offset_m[i]) < 100.0, w,
          std::string("mount.") + "xyz"[i] + "_m", "must be finite and within 100 m", mount_offset_m[i]);
  check(std::isfinite(mount_tilt_rad) && std::abs(mount_tilt_rad) < kPi / 2, w, "mount.tilt_deg",
        "must be in (-90, 90)", radToDeg(mount_tilt_rad));
  check(std::isfinite(mount_yaw_rad), w, "mount.yaw_deg", "must be finite", mount_yaw_rad);
  check(std::isfinite(mount_roll_rad), w, "mount.roll_deg", "must be finite", mount_roll_rad);
  check(image_width_px >= 16 && image_width_px <= 8192, w, "image.width_px", "must be in [16, 8192]", image_width_px);
  check(image_height_px >= 16 && image_height_px <= 8192, w, "image.height_px", "must be in [16, 8192]",
        image_height_px);

  const SonarImaging& im = imaging;
  const std::string wi = w + ".imaging";
  check(
      std::isfinite(im.tvg_spreading_exponent) && im.tvg_spreading_exponent >= 0.0 && im.tvg_spreading_exponent <= 6.0,
      wi, "tvg_spreading_exponent", "must be in [0, 6]", im.tvg_spreading_exponent);
  check(std::isfinite(im.max_footprint_m) && im.max_footprint_m > 0.0, wi, "max_footprint_m", "must be > 0",
        im.max_footprint_m);
  check(std::isfinite(im.max_asset_footprint_m) && im.max_asset_footprint_m > 0.0, wi, "max_asset_footprint_m",
        "must be > 0", im.max_asset_footprint_m);
  check(std::isfinite(im.azimuth_beamwidth_rad) && im.azimuth_beamwidth_rad > 0.0 &&
            im.azimuth_beamwidth_rad < degToRad(30.0),
        wi, "azimuth_beamwidth_deg", "must be in (0, 30)", radToDeg(im.azimuth_beamwidth_rad));
  check(std::isfinite(im.sidelobe_db) && im.sidelobe_db < 0.0, wi, "sidelobe_db", "must be < 0", im.sidelobe_db);
  check(im.sidelobe_beams >= 0 && im.sidelobe_beams <= 4096, wi, "sidelobe_beams", "must be in [0, 4096]",
        im.sidelobe_beams);
  check(std::isfinite(im.speckle_cell_m) && im.speckle_cell_m > 0.0, wi, "speckle_cell_m", "must be > 0",
        im.speckle_cell_m);
  check(std::isfinite(im.noise_db) && im.noise_db < 100.0, wi, "noise_db", "must be finite and < 100", im.noise_db);
  check(std::isfinite(im.gain_db) && std::abs(im.gain_db) < 300.0, wi, "gain_db", "must be finite", im.gain_db);
  check(std::isfinite(im.dynamic_range_db) && im.dynamic_range_db > 0.0 && im.dynamic_range_db <= 200.0, wi,
        "dynamic_range_db", "must be in (0, 200]", im.dynamic_range_db);
  check(std::isfinite(im.gamma) && im.gamma > 0.0 && im.gamma <= 10.0, wi, "gamma", "must be in (0, 10]", im.gamma);
}

std::vector<double> SonarConfig::bearings() const {
  if (!bearings_rad.empty()) return bearings_rad;
  std::vector<double> b(static_cast<size_t>(num_beams));
  const double half = horizontal_fov_rad / 2;
  for (int i = 0; i < num_beams; ++i) {
    const double t = -1.0 + (2.0 * i + 1.0) / num_beams;  // beam centres tile [-1, 1]
    // Sine spacing: equal steps in sin(theta), the natural spacing of a beamformed linear array.
    b[size_t(i)] = bearing_spacing == BearingSpacing::kUniform ? t * half : std::asin(t * std::sin(half));
  }
  return b;
}

int SonarConfig::numRangeBins() const {
  return static_cast<int>(std::ceil(max_range_m / range_resolution_m - 1e-9));
}

Isometry3 SonarConfig::mountPose() const {
  Pose3 p;
  p.x = mount_offset_m.x();
  p.y = mount_offset_m.y();
  p.z = mount_offset_m.z();
  p.roll = mount_roll_rad;
  p.pitch = mount_tilt_rad;  // positive pitch about +y points x downwards (REP 103, z up)
  p.yaw = mount_yaw_rad;
  return p.toIsometry();
}

}  // namespace flsim
