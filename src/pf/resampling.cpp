#include "flsim/pf/resampling.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "flsim/pf/pf_math.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

// Sum with 8 interleaved accumulators combined in a fixed order: deterministic, and it lets the
// compiler use SIMD lanes (a single running sum is a serial chain of dependent adds).
double blockSum(const double* v, size_t n) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) acc[k] += v[i + size_t(k)];
  for (; i < n; ++i) acc[i % 8] += v[i];
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

double blockSumSquares(const double* v, size_t n) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) acc[k] += v[i + size_t(k)] * v[i + size_t(k)];
  for (; i < n; ++i) acc[i % 8] += v[i] * v[i];
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

double blockMax(const double* v, size_t n) {
  double acc[8];
  for (int k = 0; k < 8; ++k) acc[k] = -std::numeric_limits<double>::infinity();
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) acc[k] = v[i + size_t(k)] > acc[k] ? v[i + size_t(k)] : acc[k];
  for (; i < n; ++i) acc[i % 8] = v[i] > acc[i % 8] ? v[i] : acc[i % 8];
  double m = acc[0];
  for (int k = 1; k < 8; ++k) m = acc[k] > m ? acc[k] : m;
  return m;
}

}  // namespace

double normalizeLogWeights(ParticleSet& p, std::vector<double>& w) {
  const size_t n = p.size();
  require(n > 0, "pf: cannot normalise an empty particle set");
  w.resize(n);
  double* __restrict lw = p.logw.data();
  double* __restrict wv = w.data();
  const double m = blockMax(lw, n);
  require(std::isfinite(m), "pf: log weights are not finite (max " + formatNumber(m) + ")");
  for (size_t i = 0; i < n; ++i) wv[i] = expNonPositive(lw[i] - m);
  const double sum = blockSum(wv, n);  // >= 1: the maximum contributes exp(0)
  const double inv = 1.0 / sum, shift = m + std::log(sum);
  for (size_t i = 0; i < n; ++i) {
    wv[i] *= inv;
    lw[i] -= shift;
  }
  return shift;
}

double effectiveSampleSize(const std::vector<double>& w) {
  const double s2 = blockSumSquares(w.data(), w.size());
  return s2 > 0.0 ? 1.0 / s2 : 0.0;
}

void systematicIndices(const std::vector<double>& w, double u0, std::vector<uint32_t>& index,
                       std::vector<double>& cumulative, std::vector<uint32_t>& counts) {
  // Output m takes the first particle i with C_i >= (u0 + m) / N (C the cumulative weights), so
  // particle i's outputs end at E_i = #{m : (u0 + m) / N <= C_i} = floor(N C_i - u0) + 1,
  // clamped to [0, N]; and the source of output m is #{i : E_i <= m}. Computed as a histogram
  // of E and its prefix sum: no data-dependent branch (a merge loop mispredicts about once per
  // particle, which costs more than all the arithmetic here).
  const size_t n = w.size();
  index.resize(n);
  cumulative.resize(n);
  counts.assign(n + 1, 0);
  double c = 0.0;
  for (size_t i = 0; i < n; ++i) cumulative[i] = (c += w[i]);
  const double dn = double(n);
  double* __restrict cum = cumulative.data();
  uint32_t* __restrict cnt = counts.data();
  for (size_t i = 0; i + 1 < n; ++i) {
    const double e = std::floor(dn * cum[i] - u0) + 1.0;
    cnt[size_t(e < 0.0 ? 0.0 : (e > dn ? dn : e))] += 1;
  }
  cnt[n] += 1;  // the last particle ends at N whatever the rounding of the total
  uint32_t* __restrict idx = index.data();
  uint32_t run = 0;
  for (size_t m = 0; m < n; ++m) idx[m] = (run += cnt[m]);
}

void systematicIndices(const std::vector<double>& w, double u0, std::vector<uint32_t>& index) {
  std::vector<double> cumulative;
  std::vector<uint32_t> counts;
  systematicIndices(w, u0, index, cumulative, counts);
}

double kldBound(size_t k, double error, double z) {
  if (k <= 1) return 1.0;
  const double a = 2.0 / (9.0 * double(k - 1));
  const double b = 1.0 - a + std::sqrt(a) * z;
  return double(k - 1) / (2.0 * error) * b * b * b;
}

namespace {

// KLD-adaptive multinomial resampling: draw until the bound for the occupied bins is reached.
size_t kldIndices(const KldParams& kld, const std::vector<double>& w, const ParticleSet& p, PfRng& rng,
                  ResampleScratch& sc) {
  const size_t n = w.size();
  sc.cumulative.resize(n);
  double c = 0.0;
  for (size_t i = 0; i < n; ++i) sc.cumulative[i] = (c += w[i]);
  const size_t max_n = size_t(kld.max_particles), min_n = size_t(kld.min_particles);
  size_t table_size = 16;
  while (table_size < 2 * max_n) table_size *= 2;
  sc.kld_table.assign(table_size, 0);  // 0 = empty slot (keys are stored + 1)
  sc.index.resize(max_n);
  size_t bins = 0, drawn = 0;
  const double inv_xy = 1.0 / kld.bin_xy_m, inv_yaw = 1.0 / kld.bin_yaw_rad;
  while (drawn < max_n) {
    const double u = rng.uniform() * c;
    const size_t i = std::min(
        size_t(std::upper_bound(sc.cumulative.begin(), sc.cumulative.end(), u) - sc.cumulative.begin()), n - 1);
    sc.index[drawn++] = uint32_t(i);
    const int64_t bx = int64_t(std::floor(p.x[i] * inv_xy)), by = int64_t(std::floor(p.y[i] * inv_xy));
    const int64_t bt = int64_t(std::floor(p.yaw[i] * inv_yaw));
    const uint64_t key = (uint64_t(bx & 0x1fffff) << 42 | uint64_t(by & 0x1fffff) << 21 | uint64_t(bt & 0x1fffff)) + 1;
    size_t slot = size_t(mix64(key)) & (table_size - 1);
    while (sc.kld_table[slot] != 0 && sc.kld_table[slot] != key) slot = (slot + 1) & (table_size - 1);
    if (sc.kld_table[slot] == 0) {
      sc.kld_table[slot] = key;
      ++bins;
    }
    if (drawn >= min_n && double(drawn) >= kldBound(bins, kld.error, kld.z)) break;
  }
  return drawn;
}

}  // namespace

ResampleResult resample(const PfParams& params, const std::vector<double>& w, double inject_probability, ParticleSet& p,
                        PfRng& rng, ResampleScratch& sc, const std::vector<Vector2>& orbit_centres) {
  require(!w.empty() && w.size() == p.size(), "pf: resample needs one normalised weight per particle");
  size_t out_n = w.size();
  if (params.kld.enabled) {
    out_n = kldIndices(params.kld, w, p, rng, sc);
  } else {
    systematicIndices(w, rng.uniform(), sc.index, sc.cumulative, sc.counts);
  }
  sc.x.resize(out_n);
  sc.y.resize(out_n);
  sc.yaw.resize(out_n);
  const uint32_t* __restrict idx = sc.index.data();
  for (size_t m = 0; m < out_n; ++m) {
    sc.x[m] = p.x[idx[m]];
    sc.y[m] = p.y[idx[m]];
    sc.yaw[m] = p.yaw[idx[m]];
  }
  const double rxy = params.resample.roughen_xy_m, ryaw = params.resample.roughen_yaw_rad;
  if (rxy > 0.0 || ryaw > 0.0) {
    const uint32_t key = rng.batchKey();
    double* __restrict x = sc.x.data();
    double* __restrict y = sc.y.data();
    double* __restrict yaw = sc.yaw.data();
    constexpr double kTwoPi = 6.283185307179586477, kInvTwoPi = 0.15915494309189533577;
    for (size_t m = 0; m < out_n; ++m) {
      float n0, n1, n2, n3;
      normalPairFromBits(batchBits(key, uint32_t(m), 0), batchBits(key, uint32_t(m), 1), n0, n1);
      normalPairFromBits(batchBits(key, uint32_t(m), 2), batchBits(key, uint32_t(m), 3), n2, n3);
      (void)n3;
      x[m] += rxy * double(n0);
      y[m] += rxy * double(n1);
      const double a = yaw[m] + ryaw * double(n2);
      yaw[m] = a - kTwoPi * std::floor((a + 3.14159265358979323846) * kInvTwoPi);
    }
  }
  ResampleResult result;
  if (params.orbit.fraction > 0.0 && !orbit_centres.empty()) {
    // Rotate a share of the particles about a detected asset (see OrbitParams).
    const uint32_t key = rng.batchKey();
    const size_t k = orbit_centres.size();
    for (size_t m = 0; m < out_n; ++m) {
      if (uniformFromBits(batchBits(key, uint32_t(m), 0)) >= params.orbit.fraction) continue;
      const Vector2& c = orbit_centres[std::min(k - 1, size_t(uniformFromBits(batchBits(key, uint32_t(m), 1)) * k))];
      const double phi =
          6.283185307179586 * double(uniformFromBits(batchBits(key, uint32_t(m), 2))) - 3.14159265358979323846;
      const double cp = std::cos(phi), sp = std::sin(phi), dx = sc.x[m] - c.x(), dy = sc.y[m] - c.y();
      sc.x[m] = c.x() + cp * dx - sp * dy;
      sc.y[m] = c.y() + sp * dx + cp * dy;
      sc.yaw[m] = wrapAngle(sc.yaw[m] + phi);
      ++result.orbited;
    }
  }
  if (params.recovery.enabled && inject_probability > 0.0) {
    // Random poses, uniform in the recovery disc with uniform yaw, keyed per output particle.
    const uint32_t key = rng.batchKey();
    const RecoveryParams& rc = params.recovery;
    for (size_t m = 0; m < out_n; ++m) {
      if (uniformFromBits(batchBits(key, uint32_t(m), 0)) >= inject_probability) continue;
      const double r = rc.radius_m * std::sqrt(double(uniformFromBits(batchBits(key, uint32_t(m), 1))));
      const double a = 6.283185307179586 * double(uniformFromBits(batchBits(key, uint32_t(m), 2)));
      sc.x[m] = rc.centre_m.x() + r * std::cos(a);
      sc.y[m] = rc.centre_m.y() + r * std::sin(a);
      sc.yaw[m] = 6.283185307179586 * double(uniformFromBits(batchBits(key, uint32_t(m), 3))) - 3.14159265358979323846;
      ++result.injected;
    }
  }
  // Swap the gathered arrays in (capacity is kept on both sides, so no allocation next time).
  p.x.swap(sc.x);
  p.y.swap(sc.y);
  p.yaw.swap(sc.yaw);
  p.logw.assign(out_n, -std::log(double(out_n)));
  result.particles = out_n;
  return result;
}

}  // namespace flsim
