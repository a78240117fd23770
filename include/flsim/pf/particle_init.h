#pragma once
// The initial particle sets of the paper's experiments (Sec. IV).
#include "flsim/geometry/pose.h"
#include "flsim/pf/particle_set.h"
#include "flsim/pf/pf_rng.h"

namespace flsim {

/// Localization: N particles uniform (by area) in the disc of `radius_m` around `centre`,
/// yaw uniform in [-pi, pi) (the paper: r = 100 m, N = 3000). Equal log weights -log N.
void initLocalization(ParticleSet& particles, size_t n, const Vector2& centre_m, double radius_m, PfRng& rng);

/// Tracking: N particles uniform in the disc of `radius_m` around the pose, yaw = pose yaw +
/// U(-yaw_half_width_rad, yaw_half_width_rad) (the paper: r = 1 m, pi/20, N = 1500).
void initTracking(ParticleSet& particles, size_t n, const Pose2& centre, double radius_m, double yaw_half_width_rad,
                  PfRng& rng);

}  // namespace flsim
