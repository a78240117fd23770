#pragma once
// The particles: SE(2) pose hypotheses of the vehicle (X_MB in the plane) with log weights,
// stored as a struct of arrays so the per-particle loops run on contiguous memory.
#include <cstddef>
#include <vector>

#include "flsim/geometry/pose.h"

namespace flsim {

/// N particles. x[i], y[i] [m] and yaw[i] [rad, wrapped to [-pi, pi)] are the pose of
/// particle i; logw[i] is its log weight. After normalisation sum_i exp(logw[i]) = 1; in
/// between, log weights are unnormalised and only their differences matter. All four arrays
/// always have the same size.
struct ParticleSet {
  std::vector<double> x, y, yaw, logw;

  size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }
  /// Resizes all arrays (new particles are at the origin with log weight 0).
  void resize(size_t n) {
    x.resize(n);
    y.resize(n);
    yaw.resize(n);
    logw.resize(n);
  }
  /// Reserves capacity so later resizes up to `n` do not allocate.
  void reserve(size_t n) {
    x.reserve(n);
    y.reserve(n);
    yaw.reserve(n);
    logw.reserve(n);
  }
  Pose2 pose(size_t i) const { return {x[i], y[i], yaw[i]}; }
  void setPose(size_t i, const Pose2& p) {
    x[i] = p.x;
    y[i] = p.y;
    yaw[i] = p.yaw;
  }
};

}  // namespace flsim
