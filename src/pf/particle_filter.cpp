#include "flsim/pf/particle_filter.h"

#include <algorithm>
#include <cmath>

#include "flsim/util/error.h"

namespace flsim {
namespace {

// log((1 - a) e^s + a e^x), the exponential moving average of AMCL's w_slow / w_fast kept in
// the log domain (mean likelihoods of particles 100 m off are far below 1e-308).
double logEma(double log_avg, double log_x, double a) {
  if (std::isnan(log_avg)) return log_x;
  const double p = std::log1p(-a) + log_avg, q = std::log(a) + log_x;
  const double m = std::max(p, q);
  return m + std::log(std::exp(p - m) + std::exp(q - m));
}

}  // namespace

PfUpdateStats updateFilter(const PfModel& model, PfState& state, const Pose2& increment, const PfObservation& obs,
                           bool force_resample) {
  ParticleSet& p = state.particles;
  require(!p.empty(), "pf: update of an empty particle set (initialise it first)");
  const PfParams& params = model.params();
  PfUpdateStats stats;

  predict(params.motion, increment, p, state.rng);
  stats.detections_used =
      observe(model, obs.detections, obs.z_m, obs.region_class, p, state.observation_scratch, &stats.prec_applied);

  // The weights were normalised before this update, so the log-sum after weighing is the log
  // of the mean likelihood.
  const double log_sum = normalizeLogWeights(p, state.w);
  const bool observed = stats.detections_used > 0 || stats.prec_applied;
  if (observed) {
    stats.log_mean_likelihood = log_sum;
    if (params.recovery.enabled) {
      state.log_w_slow = logEma(state.log_w_slow, log_sum, params.recovery.alpha_slow);
      state.log_w_fast = logEma(state.log_w_fast, log_sum, params.recovery.alpha_fast);
    }
  }
  stats.ess = effectiveSampleSize(state.w);

  if (force_resample || stats.ess < params.resample.ess_threshold * double(p.size())) {
    if (params.recovery.enabled && !std::isnan(state.log_w_slow))
      stats.inject_probability = std::max(0.0, 1.0 - std::exp(state.log_w_fast - state.log_w_slow));
    state.orbit_centres.clear();
    if (params.orbit.fraction > 0.0)
      for (const ObbMeasurement& d : obs.detections)
        for (int j : model.assetsOfClass(d.class_id)) {
          const Vector3 t = model.assets()[size_t(j)].X_MA.translation();
          state.orbit_centres.emplace_back(t.x(), t.y());
        }
    const ResampleResult r =
        resample(params, state.w, stats.inject_probability, p, state.rng, state.resample_scratch, state.orbit_centres);
    stats.orbited = r.orbited;
    stats.resampled = true;
    stats.injected = r.injected;
    if (stats.inject_probability > 0.0) {  // as AMCL: reset, so recovery does not snowball
      state.log_w_slow = std::numeric_limits<double>::quiet_NaN();
      state.log_w_fast = std::numeric_limits<double>::quiet_NaN();
    }
    state.w.assign(p.size(), 1.0 / double(p.size()));
  }
  stats.particles = p.size();
  return stats;
}

void estimateFilter(const PfModel& model, PfState& state, PoseEstimate& out) {
  estimatePose(state.particles, model.params().estimate, state.estimate_scratch, out);
}

}  // namespace flsim
