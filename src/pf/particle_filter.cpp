#include "flsim/pf/particle_filter.h"

#include <algorithm>
#include <cmath>

#include "flsim/pf/detection_proposal.h"
#include "flsim/pf/pf_math.h"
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
  const SensorResetParams& sr = params.sensor_reset;
  if (sr.enabled) {
    // How well the cloud explains what is seen (SensorResetParams): SAD alone first, then
    // PRec's mean likelihood over its largest, e^(L1 - L0) / alpha = (1 + (alpha - 1) mass) /
    // alpha, mass the share of the weight inside the recognised region.
    stats.detections_used =
        observeSadExplained(model, obs.detections, obs.z_m, p, state.observation_scratch, state.log_explained);
    double m = stats.detections_used > 0
                   ? std::exp(*std::max_element(state.log_explained.begin(), state.log_explained.end()))
                   : 1.0;
    if (obs.region_class > 0) {
      const double l0 = logSumExp(p.logw.data(), p.size());
      stats.prec_applied = observePrec(model, obs.region_class, p, state.observation_scratch);
      m *= std::clamp(std::exp(logSumExp(p.logw.data(), p.size()) - l0) / params.prec.alpha, 0.0, 1.0);
    }
    state.reset_explained = (1.0 - sr.smoothing) * state.reset_explained + sr.smoothing * m;
    if (stats.detections_used > 0)
      stats.reset_fraction = sr.max_fraction * std::max(0.0, 1.0 - state.reset_explained / sr.likelihood_threshold);
  } else {
    stats.detections_used =
        observe(model, obs.detections, obs.z_m, obs.region_class, p, state.observation_scratch, &stats.prec_applied);
  }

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

  // Sensor resetting resamples whenever it injects: a cloud that explains nothing can have
  // uniform weights (every particle out of view), so the ESS alone would never trigger it.
  if (force_resample || stats.ess < params.resample.ess_threshold * double(p.size()) || stats.reset_fraction > 0.0) {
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
    if (stats.reset_fraction > 0.0)
      stats.reset_injected = injectFromDetections(model, obs.detections, obs.z_m, stats.reset_fraction, p, state.rng);
    state.w.assign(p.size(), 1.0 / double(p.size()));
  }
  stats.particles = p.size();
  return stats;
}

void estimateFilter(const PfModel& model, PfState& state, PoseEstimate& out) {
  estimatePose(state.particles, model.params().estimate, state.estimate_scratch, out);
}

}  // namespace flsim
