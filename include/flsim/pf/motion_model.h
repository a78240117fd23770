#pragma once
// The prediction step: every particle moves by the odometry increment, perturbed by the noise
// of MotionNoise (pf_params.h).
#include "flsim/geometry/pose.h"
#include "flsim/pf/particle_set.h"
#include "flsim/pf/pf_params.h"
#include "flsim/pf/pf_rng.h"

namespace flsim {

/// Standard deviations (s_t [m], s_r [rad]) of the per-particle increment noise for the
/// odometry increment `u` (dx, dy in the previous body frame [m], dyaw [rad]).
struct IncrementStd {
  double translation_m;
  double rotation_rad;
};
IncrementStd incrementStd(const MotionNoise& noise, const Pose2& u);

/// X_i <- X_i * (u + noise_i) for every particle; yaws stay wrapped to [-pi, pi). Draws one
/// batch key from `rng`. Weights are unchanged. Allocation-free.
void predict(const MotionNoise& noise, const Pose2& u, ParticleSet& particles, PfRng& rng);

}  // namespace flsim
