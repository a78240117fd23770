#pragma once
// Parameters of the particle filter: plain structs with a default and a unit on every field;
// validate() names the first impossible field and never clamps. Defaults and why: docs/pf.md.
#include <string>

#include "flsim/geometry/pose.h"

namespace flsim {

/// Odometry motion model (the AMCL "alpha1..alpha4" family, for a vehicle that can sway). The
/// increment u = (dx, dy, dyaw) in the previous body frame, with t = |(dx, dy)| and r = |dyaw|,
/// is perturbed per particle by independent zero-mean Gaussians:
///   dx' = dx + N(0, s_t^2),  dy' = dy + N(0, s_t^2),  dyaw' = dyaw + N(0, s_r^2),
///   s_t^2 = alpha3 t^2 + alpha4 r^2 + min_translation_std_m^2,
///   s_r^2 = alpha1 r^2 + alpha2 t^2 + min_rotation_std_rad^2,
/// and composed: X_i <- X_i * (dx', dy', dyaw'). The noise is per update (per sonar frame); the
/// floors keep the cloud diverse when the vehicle hovers and cover unmodelled drift.
struct MotionNoise {
  double alpha1{0.05 * 0.05};  // [rad^2/rad^2] rotation variance per squared rotation
  double alpha2{0.02 * 0.02};  // [rad^2/m^2] rotation variance per squared translation
  double alpha3{0.05 * 0.05};  // [m^2/m^2] translation variance per squared translation
  double alpha4{0.05 * 0.05};  // [m^2/rad^2] translation variance per squared rotation
  // Floors: a mid-grade INS/DVL drifts by millimetres per 0.2 s frame; the floors cover that
  // and unmodelled errors. Exploration is the roughening's job (ResampleParams).
  double min_translation_std_m{0.01};          // [m] per-update floor of s_t
  double min_rotation_std_rad{degToRad(0.1)};  // [rad] per-update floor of s_r

  void validate(const std::string& where) const;
};

/// SAD observation (Algorithm 1, Eq. 5-6): dist = eta |c_hat - c_tilde|^2 + |sin(delta_hat -
/// delta_tilde)|, logw -= dist. A particle for which the asset origin falls outside the fan
/// gets dist = eta d_edge^2 + 1, d_edge the pixel distance from the detection centre to the fan
/// boundary: the best an out-of-view prediction could do, with the worst angle term.
struct SadParams {
  // [1/px^2] Balances pixel and angle errors: eta = E|sin e_delta| / E|e_c|^2. For a trained
  // YOLO-OBB on sonar, angle errors of ~4 deg (E|sin| = 0.056) and centre errors of ~5 px per
  // axis (the ~3 px of localisation noise plus the offset between the projected asset origin
  // and the centre of its echoes) give 0.056 / (2 * 5.3^2) = 0.001. The angle term is the only
  // one that tells apart poses rotated about the asset (docs/pf.md), which favours this end of
  // the range; 3 px alone would give 0.003.
  double eta{0.001};
  // [-] Outlier cap (beyond the paper; 0 = off, Eq. 6 as is): each detection's distance is
  // min(dist, outlier_distance), i.e. the likelihood mixes exp(-dist) with a floor
  // exp(-outlier_distance) for boxes the pose cannot explain (a false positive, a confused
  // class), as the "random measurement" component of a beam model does. Without it one false
  // positive in the middle of the fan costs every particle that cannot explain it
  // eta d_edge^2 + 1 ~ 40 log units, so a single stray particle that happens to explain it takes
  // all the weight. 3 (a floor of 5 %) bounds what one stray box can do to a factor of 20.
  double outlier_distance{0.0};

  /// The cap as the particle loop uses it: +inf when off.
  double cap() const;
  void validate(const std::string& where) const;
};

/// PRec observation (Algorithm 2): particles whose sonar lies in the recognised region
/// (within max range of the asset, DESIGN.md) get logw += log(alpha).
struct PrecParams {
  // [-] > 1. Per frame, a recognised region multiplies its particles' weights by alpha: 5 lets
  // PRec overturn the SAD evidence for a mirrored or rotated pose within a few frames while a
  // 5 % confusion rate cannot (docs/pf.md).
  double alpha{5.0};

  void validate(const std::string& where) const;
};

/// Resampling: systematic (low-variance) when ESS < ess_threshold * N, then roughening
/// (Gordon, Salmond & Smith 1993): every resampled particle is jittered by independent
/// zero-mean Gaussians, so copies of one parent spread out and the cloud can explore. It only
/// acts when observations made the weights uneven, i.e. when they can pick among the spread;
/// during dead reckoning (no detections, no resampling) the cloud grows with the motion noise
/// alone.
struct ResampleParams {
  double ess_threshold{0.5};              // [-] in (0, 1]; 1 = resample after every observation
  double roughen_xy_m{0.1};               // [m] std of the position jitter per axis, >= 0
  double roughen_yaw_rad{degToRad(1.5)};  // [rad] std of the yaw jitter, >= 0

  void validate(const std::string& where) const;
};

/// Augmented MCL recovery (Thrun et al., as nav2 AMCL): w_slow and w_fast follow the mean
/// observation likelihood with rates alpha_slow < alpha_fast; at each resampling a particle is
/// replaced by a random pose (uniform in the disc below, uniform yaw) with probability
/// max(0, 1 - w_fast / w_slow); whenever that is > 0 both averages restart (as AMCL does, so
/// recovery does not snowball). Off by default (the paper has no recovery).
struct RecoveryParams {
  bool enabled{false};
  double alpha_slow{0.001};    // [-] in (0, 1)
  double alpha_fast{0.1};      // [-] in (alpha_slow, 1)
  Vector2 centre_m{0.0, 0.0};  // [m] map x, y of the disc random particles are drawn from
  double radius_m{100.0};      // [m] > 0

  void validate(const std::string& where) const;
};

/// Orbit moves (beyond the paper; off by default). A detection of asset j pins the vehicle to a
/// circle of poses around j: rotating a pose by any angle about j's origin leaves the asset's
/// box centre in the image unchanged and turns only its angle (and the place region). SAD
/// selects along that circle through its angle term alone, at most 1 log unit per frame, so a
/// cloud that collapsed on the wrong part of the circle rarely finds the right one by diffusion.
/// At each resampling after a frame with detections, this share of the particles is rotated
/// about a detected asset (uniform among the frame's candidate assets) by an angle uniform in
/// [-pi, pi); SAD's angle term and PRec then weigh the new poses. With SAD alone, such moves also
/// feed the mirrored twin, which SAD cannot reject: use them with PRec.
struct OrbitParams {
  double fraction{0.0};  // [-] in [0, 1); 0 = off

  void validate(const std::string& where) const;
};

/// Sensor resetting (Lenser & Veloso 2000) with the detection as proposal (the dual proposal of
/// Thrun, Fox & Burgard's Mixture-MCL); beyond the paper, off by default. At every update, m
/// says how well the cloud explains the observations: the mean SAD likelihood sum_i w_i
/// exp(-dist_ij) of its best-explained detection j (observeSadExplained; an unexplained box
/// beside an explained one is a false positive, not a lost filter; 1 when nothing is detected),
/// times PRec's mean likelihood over its largest, (1 + (alpha - 1) mass) / alpha with mass the
/// share of the weight inside the recognised region (1 without one). s is its
/// exponential average over the updates (s starts at 1). A cloud on the true pose explains the
/// default detector's boxes with m ~ 0.93 (eta 18 px^2 + E|sin 4 deg|); a cloud that is merely
/// near (1 m, 20 deg off) with m ~ 0.5. When s < likelihood_threshold the filter has kept
/// failing to explain what it sees (isolated false positives or wrong regions do not do it:
/// two in a row take s from 0.93 to 0.76), and at each update with detections a share
/// max_fraction (1 - s / likelihood_threshold) of the particles is replaced by poses drawn from
/// the detections themselves (detection_proposal.h): a detection and a candidate asset of its
/// class uniformly, the box centre and angle perturbed by the proposal noise, either root of
/// the half-turn ambiguity. SAD and PRec then weigh the new poses like any other. A lost filter
/// (localization from a 100 m disc: ~0.05 particles start within the SAD likelihood's width of
/// the true pose) thereby puts particles on every pose that explains the detections within
/// three frames instead of hoping one was drawn nearby, and a filter locked on the mirrored twin
/// is reset by PRec's disagreement; a tracking filter explains its detections (m ~ 0.9 with the
/// default detector noise) and injects nothing.
struct SensorResetParams {
  bool enabled{false};
  double likelihood_threshold{0.75};    // [-] in (0, 1]: of the smoothed likelihood s
  double smoothing{0.1};                // [-] in (0, 1]: s <- (1 - a) s + a m at each update
  double max_fraction{0.3};             // [-] in (0, 1]: share replaced when s = 0
  double center_std_px{5.0};            // [px] >= 0, proposal noise of the box centre, per axis
  double angle_std_rad{degToRad(5.0)};  // [rad] >= 0, proposal noise of the box angle
  void validate(const std::string& where) const;
};
/// KLD-adaptive particle count (Fox 2003, as nav2 AMCL): at resampling, particles are drawn
/// until their number reaches the KLD bound for the number k of occupied (x, y, yaw) bins,
/// between min_particles and max_particles. Off by default (fixed N as in the paper).
struct KldParams {
  bool enabled{false};
  double bin_xy_m{0.5};                // [m] > 0
  double bin_yaw_rad{degToRad(10.0)};  // [rad] > 0
  double error{0.05};                  // [-] KL error bound epsilon, > 0
  double z{2.33};                      // [-] upper standard normal quantile (1 - delta = 0.99)
  int min_particles{500};              // >= 1
  int max_particles{5000};             // >= min_particles

  void validate(const std::string& where) const;
};

/// Pose estimate by clustering: particles are binned on a grid in (x, y, yaw), occupied cells
/// that touch (26-neighbourhood, yaw wrapping) form one cluster; the estimate is the weighted
/// mean of the heaviest cluster, so distinct modes are never averaged.
struct EstimateParams {
  double cell_xy_m{1.0};                // [m] > 0
  double cell_yaw_rad{degToRad(30.0)};  // [rad] in (0, pi]
  int max_modes{8};                     // modes reported, >= 1

  void validate(const std::string& where) const;
};

/// Everything the filter needs besides the map and the sonar.
struct PfParams {
  MotionNoise motion;
  SadParams sad;
  PrecParams prec;
  ResampleParams resample;
  RecoveryParams recovery;
  OrbitParams orbit;
  SensorResetParams sensor_reset;
  KldParams kld;
  EstimateParams estimate;

  void validate(const std::string& where = "pf") const;
};

}  // namespace flsim
