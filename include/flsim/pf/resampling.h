#pragma once
// Weight normalisation in the log domain, effective sample size, and resampling.
#include <cstdint>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/pf/particle_set.h"
#include "flsim/pf/pf_params.h"
#include "flsim/pf/pf_rng.h"

namespace flsim {

/// Normalises the log weights with log-sum-exp (subtract the maximum first, so particles 100 m
/// off whose log weights are -1e5 do not underflow to a zero sum) and writes the normalised
/// linear weights to `w` (resized to N). Returns log sum_i exp(logw_i) before normalisation.
/// Precondition: N > 0 and every log weight finite.
double normalizeLogWeights(ParticleSet& particles, std::vector<double>& w);

/// Effective sample size 1 / sum w_i^2 of normalised weights, in [1, N].
double effectiveSampleSize(const std::vector<double>& w);

/// Low-variance (systematic) resampling: output m copies the particle whose cumulative weight
/// interval contains (u0 + m) / N, u0 in [0, 1). Each particle i gets floor(N w_i) or
/// ceil(N w_i) copies, N w_i in expectation. Writes the source index of every output to
/// `index` (resized to N). This overload allocates its scratch; resample() uses the other.
void systematicIndices(const std::vector<double>& w, double u0, std::vector<uint32_t>& index);
/// Same with caller-owned scratch (no allocation once grown).
void systematicIndices(const std::vector<double>& w, double u0, std::vector<uint32_t>& index,
                       std::vector<double>& cumulative, std::vector<uint32_t>& counts);

/// Scratch of resample() (grown once).
struct ResampleScratch {
  std::vector<uint32_t> index;
  std::vector<double> x, y, yaw;
  std::vector<uint64_t> kld_table;
  std::vector<double> cumulative;
  std::vector<uint32_t> counts;
};

/// What one resampling did.
struct ResampleResult {
  size_t particles{0};  // N after resampling
  size_t injected{0};   // random particles (recovery)
  size_t orbited{0};    // particles moved by an orbit move
};

/// Resamples `particles` with normalised weights `w`: systematic with N outputs, or, with
/// KLD enabled, multinomial draws until the KLD bound; then, with recovery enabled, each output
/// is replaced by a random pose with probability `inject_probability`. Log weights become
/// uniform (-log N). Allocation-free once the scratch has grown to the largest N.
/// `orbit_centres` (map x, y of the assets detected in the frame) feed the orbit moves
/// (params.orbit; none when empty).
ResampleResult resample(const PfParams& params, const std::vector<double>& w, double inject_probability,
                        ParticleSet& particles, PfRng& rng, ResampleScratch& scratch,
                        const std::vector<Vector2>& orbit_centres = {});

/// The KLD bound (Fox 2003): particles needed so that, with probability 1 - delta (quantile
/// z), the KL divergence between the sample-based and the true posterior is below `error`,
/// when the samples occupy k bins.
double kldBound(size_t k, double error, double z);

}  // namespace flsim
