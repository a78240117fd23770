#include "flsim/nav/dead_reckoning.h"

#include <algorithm>
#include <cmath>

#include "flsim/nav/trajectory.h"
#include "flsim/util/error.h"

namespace flsim {

std::vector<StampedPose> deadReckon(const Pose2& start, const std::vector<InsSample>& samples) {
  std::vector<StampedPose> out;
  out.reserve(samples.size());
  Pose2 pose = start;
  for (size_t k = 0; k < samples.size(); ++k) {
    const InsSample& m = samples[k];
    if (k > 0) {
      // pose * increment, keeping the yaw continuous (Pose2::operator* wraps it).
      const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
      pose.x += c * m.increment.x - s * m.increment.y;
      pose.y += s * m.increment.x + c * m.increment.y;
      pose.yaw += m.increment.yaw;
    }
    out.push_back({m.t_s, pose, -m.depth_m});
  }
  return out;
}

DriftStats measureDrift(const Trajectory& truth, const std::vector<StampedPose>& estimate) {
  require(truth.samples.size() == estimate.size(), "measureDrift: " + std::to_string(truth.samples.size()) +
                                                       " truth samples but " + std::to_string(estimate.size()) +
                                                       " estimates");
  DriftStats d;
  d.distance_m = truth.distance();
  for (size_t k = 0; k < estimate.size(); ++k) {
    const Pose2& g = truth.samples[k].pose;
    const Pose2& e = estimate[k].pose;
    const double err = std::hypot(e.x - g.x, e.y - g.y);
    d.max_error_m = std::max(d.max_error_m, err);
    d.max_yaw_error_rad = std::max(d.max_yaw_error_rad, std::abs(wrapAngle(e.yaw - g.yaw)));
    if (k + 1 == estimate.size()) d.final_error_m = err;
  }
  d.max_error_percent = d.distance_m > 0.0 ? 100.0 * d.max_error_m / d.distance_m : 0.0;
  return d;
}

}  // namespace flsim
