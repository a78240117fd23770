#include "flsim/nav/ins_model.h"

#include <cmath>

#include "flsim/nav/trajectory.h"
#include "flsim/util/error.h"
#include "flsim/util/hash.h"
#include "flsim/util/yaml_reader.h"

namespace flsim {
namespace {

// Independent noise channels: each draws normalFromHash(hashKeys(seed, channel, k)).
enum Channel : uint64_t {
  kSurgeNoise = 1,
  kSwayNoise,
  kSurgeBias,
  kSwayBias,
  kHeadingNoise,
  kHeadingBias,
  kDepthNoise,
  kAltitudeNoise,
};

double gauss(uint64_t seed, Channel c, size_t k) {
  return static_cast<double>(normalFromHash(hashKeys(seed, static_cast<uint64_t>(c), static_cast<uint64_t>(k))));
}

// A first-order Gauss-Markov process started from its stationary distribution.
struct GaussMarkov {
  double phi{1.0}, drive{0.0}, value{0.0};
  GaussMarkov(double sigma, double tau_s, double dt_s, double first_normal) {
    phi = std::exp(-dt_s / tau_s);
    drive = sigma * std::sqrt(std::max(0.0, 1.0 - phi * phi));
    value = sigma * first_normal;
  }
  void step(double normal) { value = phi * value + drive * normal; }
};

}  // namespace

void InsConfig::validate(const std::string& where) const {
  // Finite and >= 0, and below what could still describe an INS/DVL (far above, the dead
  // reckoning is numbers, not a trajectory).
  requireInRange(velocity_noise_mps, 0.0, 10.0, yamlWhere(where, "velocity_noise_mps"));
  requireInRange(velocity_bias_mps, 0.0, 10.0, yamlWhere(where, "velocity_bias_mps"));
  require(velocity_bias_tau_s > 0.0,
          yamlWhere(where, "velocity_bias_tau_s") + ": must be > 0, got " + formatNumber(velocity_bias_tau_s));
  requireInRange(velocity_bias_tau_s, 0.0, 1e7, yamlWhere(where, "velocity_bias_tau_s"));
  requireInRange(radToDeg(heading_noise_rad), 0.0, 90.0, yamlWhere(where, "heading_noise_deg"));
  requireInRange(radToDeg(heading_bias_rad), 0.0, 90.0, yamlWhere(where, "heading_bias_deg"));
  require(heading_bias_tau_s > 0.0,
          yamlWhere(where, "heading_bias_tau_s") + ": must be > 0, got " + formatNumber(heading_bias_tau_s));
  requireInRange(heading_bias_tau_s, 0.0, 1e7, yamlWhere(where, "heading_bias_tau_s"));
  requireInRange(depth_noise_m, 0.0, 100.0, yamlWhere(where, "depth_noise_m"));
  requireInRange(altitude_noise_m, 0.0, 100.0, yamlWhere(where, "altitude_noise_m"));
}

std::vector<InsSample> simulateIns(const Trajectory& trajectory, const InsConfig& config, uint64_t seed,
                                   double seabed_z) {
  config.validate("ins");
  const std::vector<TrajectorySample>& truth = trajectory.samples;
  std::vector<InsSample> out(truth.size());
  if (truth.empty()) return out;
  const double dt = trajectory.dt_s;
  GaussMarkov bias_u(config.velocity_bias_mps, config.velocity_bias_tau_s, dt, gauss(seed, kSurgeBias, 0));
  GaussMarkov bias_v(config.velocity_bias_mps, config.velocity_bias_tau_s, dt, gauss(seed, kSwayBias, 0));
  GaussMarkov bias_h(config.heading_bias_rad, config.heading_bias_tau_s, dt, gauss(seed, kHeadingBias, 0));
  double prev_heading = 0.0;
  for (size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) {
      bias_u.step(gauss(seed, kSurgeBias, k));
      bias_v.step(gauss(seed, kSwayBias, k));
      bias_h.step(gauss(seed, kHeadingBias, k));
    }
    const TrajectorySample& gt = truth[k];
    const Vector2 v_err(bias_u.value + config.velocity_noise_mps * gauss(seed, kSurgeNoise, k),
                        bias_v.value + config.velocity_noise_mps * gauss(seed, kSwayNoise, k));
    InsSample& m = out[k];
    m.t_s = gt.t_s;
    m.velocity_body_mps = gt.velocity_body_mps + v_err;
    m.heading_rad = gt.pose.yaw + bias_h.value + config.heading_noise_rad * gauss(seed, kHeadingNoise, k);
    m.depth_m = -gt.z + config.depth_noise_m * gauss(seed, kDepthNoise, k);
    m.altitude_m = (gt.z - seabed_z) + config.altitude_noise_m * gauss(seed, kAltitudeNoise, k);
    if (k > 0) {
      // The DVL integrates the true displacement over the interval plus its velocity error; the
      // rotation is the difference of two heading fixes, so heading error does not accumulate.
      const Pose2& a = truth[k - 1].pose;
      const Pose2& b = gt.pose;
      const double c = std::cos(a.yaw), s = std::sin(a.yaw);
      const double dx = b.x - a.x, dy = b.y - a.y;
      m.increment.x = c * dx + s * dy + dt * v_err.x();
      m.increment.y = -s * dx + c * dy + dt * v_err.y();
      m.increment.yaw = m.heading_rad - prev_heading;
    }
    prev_heading = m.heading_rad;
  }
  return out;
}

}  // namespace flsim
