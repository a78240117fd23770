#include "flsim/pf/pf_params.h"

#include <cmath>
#include <limits>
#include <utility>

#include "flsim/util/error.h"

namespace flsim {
namespace {

void finitePositive(double v, const std::string& where, const char* field) {
  require(std::isfinite(v) && v > 0.0, where + "." + field + ": must be a finite number > 0, got " + formatNumber(v));
}

}  // namespace

void MotionNoise::validate(const std::string& where) const {
  // Bounded as well: far above, the particles' poses overflow to inf and NaN.
  for (const auto& [alpha, field] : {std::pair{alpha1, ".alpha1"}, std::pair{alpha2, ".alpha2"},
                                     std::pair{alpha3, ".alpha3"}, std::pair{alpha4, ".alpha4"}})
    requireInRange(alpha, 0.0, 100.0, where + field);
  requireInRange(min_translation_std_m, 0.0, 1000.0, where + ".min_translation_std_m");
  requireInRange(radToDeg(min_rotation_std_rad), 0.0, 180.0, where + ".min_rotation_std_deg");
}

double SadParams::cap() const {
  return outlier_distance > 0.0 ? outlier_distance : std::numeric_limits<double>::infinity();
}

void SadParams::validate(const std::string& where) const {
  finitePositive(eta, where, "eta");
  require(std::isfinite(outlier_distance) && outlier_distance >= 0.0,
          where + ".outlier_distance: must be a finite number >= 0 (0 = off), got " + formatNumber(outlier_distance));
}

void PrecParams::validate(const std::string& where) const {
  require(std::isfinite(alpha) && alpha > 1.0,
          where + ".alpha: must be a finite number > 1, got " + formatNumber(alpha));
}

void ResampleParams::validate(const std::string& where) const {
  require(std::isfinite(ess_threshold) && ess_threshold > 0.0 && ess_threshold <= 1.0,
          where + ".ess_threshold: must be in (0, 1], got " + formatNumber(ess_threshold));
  requireInRange(roughen_xy_m, 0.0, 1000.0, where + ".roughen_xy_m");
  requireInRange(radToDeg(roughen_yaw_rad), 0.0, 180.0, where + ".roughen_yaw_deg");
}

void RecoveryParams::validate(const std::string& where) const {
  require(std::isfinite(alpha_slow) && alpha_slow > 0.0 && alpha_slow < 1.0,
          where + ".alpha_slow: must be in (0, 1), got " + formatNumber(alpha_slow));
  require(std::isfinite(alpha_fast) && alpha_fast > alpha_slow && alpha_fast < 1.0,
          where + ".alpha_fast: must be in (alpha_slow, 1), got " + formatNumber(alpha_fast));
  require(std::isfinite(centre_m.x()) && std::isfinite(centre_m.y()), where + ".centre_m: must be finite");
  finitePositive(radius_m, where, "radius_m");
  requireInRange(radius_m, 0.0, 1e5, where + ".radius_m");
}

void OrbitParams::validate(const std::string& where) const {
  require(std::isfinite(fraction) && fraction >= 0.0 && fraction < 1.0,
          where + ".fraction: must be in [0, 1), got " + formatNumber(fraction));
}

void SensorResetParams::validate(const std::string& where) const {
  require(std::isfinite(likelihood_threshold) && likelihood_threshold > 0.0 && likelihood_threshold <= 1.0,
          where + ".likelihood_threshold: must be in (0, 1], got " + formatNumber(likelihood_threshold));
  require(std::isfinite(smoothing) && smoothing > 0.0 && smoothing <= 1.0,
          where + ".smoothing: must be in (0, 1], got " + formatNumber(smoothing));
  require(std::isfinite(max_fraction) && max_fraction > 0.0 && max_fraction <= 1.0,
          where + ".max_fraction: must be in (0, 1], got " + formatNumber(max_fraction));
  require(std::isfinite(center_std_px) && center_std_px >= 0.0,
          where + ".center_std_px: must be a finite number >= 0, got " + formatNumber(center_std_px));
  requireInRange(radToDeg(angle_std_rad), 0.0, 180.0, where + ".angle_std_deg");
}

void KldParams::validate(const std::string& where) const {
  finitePositive(bin_xy_m, where, "bin_xy_m");
  require(bin_yaw_rad > 0.0, where + ".bin_yaw_deg: must be > 0, got " + formatNumber(radToDeg(bin_yaw_rad)));
  requireInRange(radToDeg(bin_yaw_rad), 0.0, 360.0, where + ".bin_yaw_deg");
  finitePositive(error, where, "error");
  finitePositive(z, where, "z");
  require(min_particles >= 1, where + ".min_particles: must be >= 1, got " + std::to_string(min_particles));
  require(max_particles >= min_particles, where + ".max_particles: must be >= min_particles (" +
                                              std::to_string(min_particles) + "), got " +
                                              std::to_string(max_particles));
}

void EstimateParams::validate(const std::string& where) const {
  finitePositive(cell_xy_m, where, "cell_xy_m");
  require(std::isfinite(cell_yaw_rad) && cell_yaw_rad > 0.0 && cell_yaw_rad <= kPi,
          where + ".cell_yaw_deg: must be in (0, 180], got " + formatNumber(radToDeg(cell_yaw_rad)));
  require(max_modes >= 1, where + ".max_modes: must be >= 1, got " + std::to_string(max_modes));
}

void PfParams::validate(const std::string& where) const {
  motion.validate(where + ".motion");
  sad.validate(where + ".sad");
  prec.validate(where + ".prec");
  resample.validate(where + ".resample");
  if (recovery.enabled) recovery.validate(where + ".recovery");
  orbit.validate(where + ".orbit");
  sensor_reset.validate(where + ".sensor_reset");
  if (kld.enabled) kld.validate(where + ".kld");
  estimate.validate(where + ".estimate");
}

}  // namespace flsim
