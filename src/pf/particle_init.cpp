#include "flsim/pf/particle_init.h"

#include <cmath>

#include "flsim/util/error.h"

namespace flsim {
namespace {

void checkInit(size_t n, double radius_m, const char* what) {
  require(n > 0, std::string(what) + ": the particle count must be >= 1");
  require(std::isfinite(radius_m) && radius_m >= 0.0,
          std::string(what) + ": disc radius must be a finite number >= 0, got " + formatNumber(radius_m));
}

}  // namespace

void initLocalization(ParticleSet& p, size_t n, const Vector2& centre, double radius_m, PfRng& rng) {
  checkInit(n, radius_m, "localization init");
  p.resize(n);
  const double logw = -std::log(double(n));
  for (size_t i = 0; i < n; ++i) {
    const double r = radius_m * std::sqrt(rng.uniform()), a = 2.0 * kPi * rng.uniform();
    p.x[i] = centre.x() + r * std::cos(a);
    p.y[i] = centre.y() + r * std::sin(a);
    p.yaw[i] = 2.0 * kPi * rng.uniform() - kPi;
    p.logw[i] = logw;
  }
}

void initTracking(ParticleSet& p, size_t n, const Pose2& centre, double radius_m, double yaw_half_width_rad,
                  PfRng& rng) {
  checkInit(n, radius_m, "tracking init");
  require(std::isfinite(yaw_half_width_rad) && yaw_half_width_rad >= 0.0,
          "tracking init: yaw half width must be a finite number >= 0, got " + formatNumber(yaw_half_width_rad));
  p.resize(n);
  const double logw = -std::log(double(n));
  for (size_t i = 0; i < n; ++i) {
    const double r = radius_m * std::sqrt(rng.uniform()), a = 2.0 * kPi * rng.uniform();
    p.x[i] = centre.x + r * std::cos(a);
    p.y[i] = centre.y + r * std::sin(a);
    p.yaw[i] = wrapAngle(centre.yaw + yaw_half_width_rad * (2.0 * rng.uniform() - 1.0));
    p.logw[i] = logw;
  }
}

}  // namespace flsim
