#pragma once
// INS/DVL error model and dead reckoning. The measurements are a pure function of the ground
// truth, the configuration and a seed (counter-based hashing per sample and channel), so the
// same mission and seed give bit-identical measurements on any machine and thread count.
//
// Model, per INS sample k (period dt = 1 / ins_rate_hz):
//   velocity (DVL, body frame, surge and sway independently):
//       v_meas = v_true + b_v[k] + n_v[k],   n_v ~ N(0, velocity_noise_mps^2)
//       b_v[k] = phi_v b_v[k-1] + sqrt(1 - phi_v^2) velocity_bias_mps w[k],  phi_v = exp(-dt / tau_v)
//       (first-order Gauss-Markov, stationary from k = 0: b_v[0] ~ N(0, velocity_bias_mps^2))
//   heading (AHRS / INS): h_meas = yaw_true + b_h[k] + n_h[k], b_h Gauss-Markov as above
//   depth and altitude: true value + N(0, depth_noise_m^2) and N(0, altitude_noise_m^2)
// The odometry increment handed to a filter is the true body-frame displacement since sample
// k-1 plus dt times the velocity error, and dyaw = h_meas[k] - h_meas[k-1].
#include <cstdint>
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"

namespace flsim {

struct Trajectory;

/// Error parameters of the INS/DVL. Defaults model a mid-grade INS aided by a DVL: heading
/// bias 0.15 deg with white noise 0.02 deg, DVL white noise 1 cm/s per sample and a velocity
/// bias of 4.5 mm/s that wanders over about five minutes. A constant body-frame bias cancels
/// over a loop that faces the asset (the body turns a full circle), so the bias must vary within
/// a lap to give the drift such systems show: with these values dead reckoning over the shipped
/// missions drifts 0.2-0.5 % of the distance travelled (mean ~0.3 %, measured in the tests).
struct InsConfig {
  double velocity_noise_mps{0.01};           // [m/s] white noise std per sample, per body axis
  double velocity_bias_mps{0.0045};          // [m/s] steady-state std of the Gauss-Markov bias, per axis
  double velocity_bias_tau_s{300.0};         // [s] correlation time of the velocity bias, > 0
  double heading_noise_rad{degToRad(0.02)};  // [rad] white noise std per sample
  double heading_bias_rad{degToRad(0.15)};   // [rad] steady-state std of the heading bias
  double heading_bias_tau_s{1800.0};         // [s] correlation time of the heading bias, > 0
  double depth_noise_m{0.02};                // [m] depth sensor white noise std
  double altitude_noise_m{0.05};             // [m] altimeter white noise std

  /// Throws Error("<where>.<field>: ...") for a negative or non-finite value or tau <= 0.
  void validate(const std::string& where) const;
};

/// One INS/DVL output, at the time of a trajectory sample.
struct InsSample {
  double t_s{0.0};                      // [s] mission time
  Vector2 velocity_body_mps{0.0, 0.0};  // [m/s] measured surge (x) and sway (y)
  double heading_rad{0.0};              // [rad] measured heading, continuous (not wrapped)
  Pose2 increment;                      // odometry since the previous sample, in the previous
                                        // measured body frame [m, m, rad]; identity at k = 0
  double depth_m{0.0};                  // [m] measured depth below the map origin (-z)
  double altitude_m{0.0};               // [m] measured height above the seabed plane
};

/// The measurement of every trajectory sample. `seabed_z` is the seabed plane's z in M (for
/// the altimeter). Precondition: config validated, trajectory non-empty with a constant period.
std::vector<InsSample> simulateIns(const Trajectory& trajectory, const InsConfig& config, uint64_t seed,
                                   double seabed_z);

}  // namespace flsim
