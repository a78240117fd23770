#pragma once
// A stamped planar pose with height: the unit of trajectory files, dead reckoning and estimates.
#include "flsim/geometry/pose.h"

namespace flsim {

/// A stamped planar pose with height, the unit of trajectory files.
struct StampedPose {
  double t_s{0.0};  // [s]
  Pose2 pose;       // [m, m, rad]
  double z{0.0};    // [m] map z (up)
};

}  // namespace flsim
