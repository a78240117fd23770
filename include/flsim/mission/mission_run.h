#pragma once
// One closed-loop run: ground truth -> INS/DVL measurements -> filter prediction; at every sonar
// time the frame is rendered from the true sonar pose (X_MS = X_MB * X_BS), perception looks at
// it, the filter is updated and its estimate recorded. No file I/O: results come back as
// values, and an optional callback sees every frame (the CLI writes images from it), so the
// evaluation harness can run many missions in one process.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "flsim/mission/mission_frames.h"
#include "flsim/mission/mission_options.h"
#include "flsim/mission/mission_setup.h"
#include "flsim/nav/stamped_pose.h"
#include "flsim/perception/detection.h"
#include "flsim/pf/pose_estimate.h"
#include "flsim/sonar/sonar_frame.h"

namespace flsim {

/// What happened at one sonar frame (one filter update).
struct StepRecord {
  size_t frame{0};
  double t_s{0.0};                  // [s] mission time
  double distance_m{0.0};           // [m] ground-truth path length so far
  Pose2 truth;                      // X_MB
  Pose2 estimate;                   // the heaviest mode's mean
  Pose2 dead_reckoning;             // INS/DVL dead reckoning from the true start
  double position_error_m{0.0};     // [m] |estimate - truth| (x, y)
  double yaw_error_rad{0.0};        // [rad] wrap(estimate - truth)
  double dr_position_error_m{0.0};  // [m] dead reckoning's
  double position_std_m{0.0};       // [m] sqrt(trace of the heaviest mode's x-y covariance)
  double ess{0.0};                  // effective sample size before resampling
  bool resampled{false};
  size_t particles{0};
  size_t injected{0};           // particles replaced this update (recovery or sensor resetting)
  size_t clusters{0};           // modes found by the estimate
  double top_mode_weight{0.0};  // [0, 1]
  int detections{0};            // boxes from the detector
  int true_detections{0};       // of which from a real asset
  int detections_used{0};       // used by SAD (0 when SAD is off... or class unknown)
  int region_class{0};          // PRec output (0 = none)
  int true_region_class{0};     // the frame's label
  bool prec_applied{false};
  bool rendered{false};  // false: no asset could be in view, render skipped
};

/// A particle cloud kept for the map plot (evenly strided subset).
struct ParticleSnapshot {
  double t_s{0.0};
  double distance_m{0.0};
  std::vector<double> x, y, yaw;
};

/// Summary figures of a run. Errors are taken at the sonar frames.
struct MissionMetrics {
  size_t frames{0};
  size_t frames_rendered{0};
  double duration_s{0.0};  // [s] mission time
  double distance_m{0.0};  // [m] ground-truth path length
  double final_position_error_m{0.0};
  double final_yaw_error_rad{0.0};
  double mean_position_error_m{0.0};  // over all frames
  double rmse_position_m{0.0};
  double mean_abs_yaw_error_rad{0.0};
  double max_position_error_m{0.0};
  // Convergence: the first frame from which the position error stays below
  // converged_error_m and |yaw error| below converged_yaw_rad until the end.
  bool converged{false};
  double convergence_distance_m{-1.0};  // [m] distance travelled at that frame (-1: never)
  double convergence_time_s{-1.0};      // [s]
  double mean_position_error_after_convergence_m{-1.0};
  double mean_abs_yaw_error_after_convergence_rad{-1.0};
  double dr_final_position_error_m{0.0};
  double dr_max_position_error_m{0.0};
  // Perception.
  size_t detections{0}, true_detections{0}, false_detections{0};
  size_t region_frames{0}, region_correct{0};  // frames with a true region, correct answers
  // Timing [s] on this machine, and the speed against mission time.
  double wall_time_s{0.0};
  double render_time_s{0.0};
  double perception_time_s{0.0};
  double filter_time_s{0.0};            // updates (predict + observations + resampling)
  double estimate_time_s{0.0};          // clustering
  double mean_update_us{0.0};           // [us] per filter update
  double mission_realtime_factor{0.0};  // duration_s / wall_time_s
};

struct MissionResult {
  std::string mission_name;
  MissionOptions options;
  size_t particles{0};  // initial N
  double init_radius_m{0.0};
  std::vector<StampedPose> truth;           // at the INS rate
  std::vector<StampedPose> dead_reckoning;  // at the INS rate
  std::vector<StampedPose> estimate;        // at the sonar rate
  std::vector<StepRecord> steps;
  std::vector<ParticleSnapshot> snapshots;
  MissionMetrics metrics;
};

/// What the frame callback sees (valid during the call only).
struct FrameView {
  const StepRecord& step;
  const SonarFrame& frame;  // rendered (every frame is, when a callback is set)
  const std::vector<Detection>& detections;
  const PlaceRecognition& place;
  const Isometry3& X_MS_true;
  const PoseEstimate& estimate;
};
using FrameCallback = std::function<void(const FrameView&)>;

/// Runs the closed loop once. Throws Error for invalid options. Deterministic: the same setup
/// and options give the same result bits (timings aside) for any thread count. With
/// `on_frame`, every frame is rendered and passed to it. With `frames` (renderMissionFrames of
/// this setup) and no `on_frame`, nothing is rendered: perception reads the cached pixel counts,
/// and the records are bit-identical to a rendered run (StepRecord::rendered then says whether
/// the frame would have been rendered). Throws Error when `frames` does not fit the mission.
MissionResult runMission(const MissionSetup& setup, const MissionOptions& options, const FrameCallback& on_frame = {},
                         const MissionFrames* frames = nullptr);

}  // namespace flsim
