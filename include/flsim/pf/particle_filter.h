#pragma once
// One filter step, as the paper's loop runs it at each sonar frame: predict with the odometry
// since the last frame, weigh with SAD and PRec, normalise, resample when the effective sample
// size is low. The model (PfModel) is immutable; everything that changes is in PfState, owned by
// the caller (MuJoCo's mjModel / mjData split), so many filters can share one model.
#include <cmath>
#include <limits>
#include <vector>

#include "flsim/pf/motion_model.h"
#include "flsim/pf/observation.h"
#include "flsim/pf/particle_set.h"
#include "flsim/pf/pf_model.h"
#include "flsim/pf/pf_rng.h"
#include "flsim/pf/pose_estimate.h"
#include "flsim/pf/resampling.h"

namespace flsim {

/// The mutable state of one filter: particles, random stream, scratch, recovery averages.
struct PfState {
  ParticleSet particles;
  PfRng rng;
  ObservationScratch observation_scratch;
  ResampleScratch resample_scratch;
  EstimateScratch estimate_scratch;
  std::vector<double> w;               // normalised linear weights of the last normalisation
  std::vector<Vector2> orbit_centres;  // scratch: assets detected in this frame (orbit moves)
  // Augmented MCL: log of the slow and fast averages of the mean likelihood (NaN = unset).
  double log_w_slow{std::numeric_limits<double>::quiet_NaN()};
  double log_w_fast{std::numeric_limits<double>::quiet_NaN()};

  // Sensor resetting: exponential average of how well the cloud explains its detections
  // (starts at 1: explained), and scratch.
  double reset_explained{1.0};
  std::vector<double> log_explained;
  explicit PfState(uint64_t seed = 1) : rng(seed) {}
};

/// What the sensors said at one frame.
struct PfObservation {
  std::vector<ObbMeasurement> detections;  // SAD input (empty: no SAD update)
  int region_class{0};                     // PRec input (0 = none: no PRec update)
  double z_m{0.0};                         // [m] vehicle map z (depth sensor)
};

/// What one update did.
struct PfUpdateStats {
  int detections_used{0};
  bool prec_applied{false};
  // log of the mean observation likelihood sum_i w_i exp(-dist_i) alpha^[in region]; NaN when
  // the frame carried no observation.
  double log_mean_likelihood{std::numeric_limits<double>::quiet_NaN()};
  double ess{0.0};  // effective sample size after weighing, before resampling
  bool resampled{false};
  double inject_probability{0.0};  // recovery: max(0, 1 - w_fast / w_slow) at this update
  size_t injected{0};
  size_t orbited{0};           // particles moved by orbit moves
  double reset_fraction{0.0};  // sensor resetting: share of particles to replace at this update
  size_t reset_injected{0};    // particles replaced by poses drawn from the detections
  size_t particles{0};         // N after the update
};

/// predict -> SAD -> PRec -> normalise -> resample if ESS < threshold N. Single-threaded and
/// deterministic (the same state and inputs give the same bits). Allocation-free once the
/// scratch has grown. Precondition: the particle set is non-empty and normalised (as the
/// init functions leave it). `force_resample` resamples regardless of the ESS (benchmarks).
PfUpdateStats updateFilter(const PfModel& model, PfState& state, const Pose2& increment,
                           const PfObservation& observation, bool force_resample = false);

/// The clustered estimate of the current particles (uses the state's scratch).
void estimateFilter(const PfModel& model, PfState& state, PoseEstimate& out);

}  // namespace flsim
