#pragma once
// Benchmarks of the closed loop for `flsim bench`: the filter update on a scene's map, and a
// whole mission against mission time.
#include <string>

#include "flsim/mission/mission_run.h"
#include "flsim/pf/pf_benchmark.h"

namespace flsim {

/// benchmarkPfUpdate on the scene's map from the pose (on a grid of 8-16 m rings around each
/// asset, facing it +-40 deg, at 3 m altitude) that sees the most assets at once: the heaviest
/// realistic SAD update. `pose_out`, when non-null, receives that pose.
PfBenchResult benchmarkPfOnScene(const Scene& scene, const SonarConfig& sonar, size_t particles, int updates,
                                 int rounds, Pose2* pose_out = nullptr);

}  // namespace flsim
