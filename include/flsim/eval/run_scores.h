#pragma once
// Scoring one closed-loop run as the paper does (Sec. IV: "evaluated each time the vehicle
// navigates 1 meter"), with the definitions it leaves out (EvalDefinitions, docs/eval.md):
// the errors are sampled at every multiple of sample_spacing_m of travelled distance; the run
// succeeds when, from some sample (the convergence sample) to the end of the mission, the
// position error stays below success_error_m and |yaw error| below success_yaw_rad; its
// accuracy is the mean and standard deviation of the position error over the samples from the
// convergence sample on.
#include <vector>

#include "flsim/eval/eval_config.h"
#include "flsim/mission/mission_run.h"

namespace flsim {

struct RunScores {
  // Samples: at the marks k * sample_spacing_m, k = 1, 2, ... up to the mission's distance,
  // the errors of the first sonar frame whose travelled distance reaches the mark.
  std::vector<double> distance_m;        // [m] the marks
  std::vector<double> position_error_m;  // [m]
  std::vector<double> yaw_error_rad;     // [rad] estimate - truth, wrapped to [-pi, pi)
  bool success{false};
  long convergence_sample{-1};          // index of the first sample of the good tail; -1 = none
  double convergence_distance_m{-1.0};  // [m] its mark; -1 = never converged
  double accuracy_mean_m{-1.0};         // [m] mean position error from convergence on; -1 = failed
  double accuracy_std_m{-1.0};          // [m] its (population) standard deviation
};

/// Samples and scores a run's records (in frame order, distance non-decreasing). A mission
/// shorter than one spacing has no samples and does not succeed.
RunScores scoreRun(const std::vector<StepRecord>& steps, const EvalDefinitions& definitions);

}  // namespace flsim
