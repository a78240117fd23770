#include "flsim/eval/run_scores.h"

#include <cmath>

namespace flsim {

RunScores scoreRun(const std::vector<StepRecord>& steps, const EvalDefinitions& d) {
  RunScores s;
  if (steps.empty()) return s;
  const double total = steps.back().distance_m;
  size_t f = 0;
  for (long k = 1;; ++k) {
    const double mark = double(k) * d.sample_spacing_m;
    // Marks are compared with a tolerance of 1e-9 m so that a distance of 2.9999999999 after
    // three 1 m legs still counts as reaching 3 m.
    if (mark > total + 1e-9) break;
    while (f < steps.size() && steps[f].distance_m < mark - 1e-9) ++f;
    if (f == steps.size()) break;
    s.distance_m.push_back(mark);
    s.position_error_m.push_back(steps[f].position_error_m);
    s.yaw_error_rad.push_back(steps[f].yaw_error_rad);
  }
  // The good tail: walk back from the last sample while both bounds hold.
  size_t first = s.distance_m.size();
  while (first > 0 && s.position_error_m[first - 1] < d.success_error_m &&
         std::abs(s.yaw_error_rad[first - 1]) < d.success_yaw_rad)
    --first;
  if (first == s.distance_m.size()) return s;
  s.success = true;
  s.convergence_sample = long(first);
  s.convergence_distance_m = s.distance_m[first];
  double sum = 0.0;
  const size_t n = s.distance_m.size() - first;
  for (size_t i = first; i < s.distance_m.size(); ++i) sum += s.position_error_m[i];
  s.accuracy_mean_m = sum / double(n);
  double var = 0.0;
  for (size_t i = first; i < s.distance_m.size(); ++i)
    var += (s.position_error_m[i] - s.accuracy_mean_m) * (s.position_error_m[i] - s.accuracy_mean_m);
  s.accuracy_std_m = std::sqrt(var / double(n));
  return s;
}

}  // namespace flsim
