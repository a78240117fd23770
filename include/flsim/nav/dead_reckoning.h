#pragma once
// Dead reckoning from INS/DVL increments, and how far it drifts from the ground truth.
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/nav/ins_model.h"
#include "flsim/nav/stamped_pose.h"

namespace flsim {

struct Trajectory;

/// Integrates the increments from `start` (pose_k = pose_{k-1} * increment_k); z from the
/// measured depth. One output per sample.
std::vector<StampedPose> deadReckon(const Pose2& start, const std::vector<InsSample>& samples);

/// How far dead reckoning wandered from the truth (both sampled at the same times).
struct DriftStats {
  double distance_m{0.0};         // [m] distance travelled (ground truth)
  double final_error_m{0.0};      // [m] horizontal position error at the last sample
  double max_error_m{0.0};        // [m] largest horizontal position error
  double max_error_percent{0.0};  // [%] 100 * max_error_m / distance_m: the "drift of x % of
                                  // distance travelled" INS/DVL data sheets quote
  double max_yaw_error_rad{0.0};  // [rad] largest |wrapped yaw error|
};

/// Compares dead reckoning with the ground truth sample by sample. Precondition: same length.
DriftStats measureDrift(const Trajectory& truth, const std::vector<StampedPose>& estimate);

}  // namespace flsim
