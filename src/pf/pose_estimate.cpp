#include "flsim/pf/pose_estimate.h"

#include <algorithm>
#include <cmath>

#include "flsim/pf/pf_math.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

constexpr int64_t kCellBias = int64_t(1) << 22;  // cell indices in [-2^22, 2^22): +-4000 km at 1 m

uint32_t findRoot(std::vector<uint32_t>& parent, uint32_t a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];  // path halving
    a = parent[a];
  }
  return a;
}

void unite(std::vector<uint32_t>& parent, uint32_t a, uint32_t b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a == b) return;
  if (a < b) std::swap(a, b);
  parent[a] = b;  // the lower cell index becomes the root: deterministic
}

// Sorts (key, index) pairs by key, keeping the given order among equal keys (so pairs built in
// index order end up ordered exactly as std::sort orders them): LSD radix sort, 8 bits a pass,
// over the bits in which the keys differ. Keys are non-negative.
void sortByKey(std::vector<std::pair<int64_t, uint32_t>>& v, std::vector<std::pair<int64_t, uint32_t>>& tmp) {
  if (v.size() < 2) return;
  int64_t lo = v.front().first, hi = lo;
  for (const auto& e : v) lo = std::min(lo, e.first), hi = std::max(hi, e.first);
  const uint64_t span = uint64_t(hi - lo);
  tmp.resize(v.size());
  for (int shift = 0; shift < 64 && (span >> shift) != 0; shift += 8) {
    size_t count[257] = {};
    for (const auto& e : v) ++count[((uint64_t(e.first - lo) >> shift) & 0xffU) + 1];
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (const auto& e : v) tmp[count[(uint64_t(e.first - lo) >> shift) & 0xffU]++] = e;
    v.swap(tmp);
  }
}

}  // namespace

void estimatePose(const ParticleSet& p, const EstimateParams& params, EstimateScratch& sc, PoseEstimate& out) {
  const size_t n = p.size();
  require(n > 0, "pf: cannot estimate from an empty particle set");
  // Normalised weights.
  sc.w.resize(n);
  double m = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) m = std::max(m, p.logw[i]);
  require(std::isfinite(m), "pf: log weights are not finite");
  double total = 0.0;
  for (size_t i = 0; i < n; ++i) total += (sc.w[i] = expNonPositive(p.logw[i] - m));
  for (size_t i = 0; i < n; ++i) sc.w[i] /= total;

  // Cell key of every particle, sorted.
  const int64_t n_yaw = std::max<int64_t>(1, int64_t(std::ceil(2.0 * kPi / params.cell_yaw_rad - 1e-9)));
  const double inv_xy = 1.0 / params.cell_xy_m, inv_yaw = 1.0 / params.cell_yaw_rad;
  auto cellIndex = [](double v) { return std::clamp<int64_t>(int64_t(std::floor(v)), -kCellBias + 1, kCellBias - 2); };
  auto makeKey = [n_yaw](int64_t ix, int64_t iy, int64_t it) {
    return ((ix + kCellBias) * (2 * kCellBias) + (iy + kCellBias)) * n_yaw + it;
  };
  sc.keyed.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int64_t ix = cellIndex(p.x[i] * inv_xy), iy = cellIndex(p.y[i] * inv_xy);
    const int64_t it = std::clamp<int64_t>(int64_t(std::floor((wrapAngle(p.yaw[i]) + kPi) * inv_yaw)), 0, n_yaw - 1);
    sc.keyed[i] = {makeKey(ix, iy, it), uint32_t(i)};
  }
  sortByKey(sc.keyed, sc.keyed_tmp);

  // Occupied cells.
  sc.cell_key.clear();
  sc.cell_begin.clear();
  for (size_t k = 0; k < n; ++k)
    if (k == 0 || sc.keyed[k].first != sc.keyed[k - 1].first) {
      sc.cell_key.push_back(sc.keyed[k].first);
      sc.cell_begin.push_back(uint32_t(k));
    }
  const size_t cells = sc.cell_key.size();
  sc.cell_begin.push_back(uint32_t(n));
  sc.parent.resize(cells);
  for (size_t c = 0; c < cells; ++c) sc.parent[c] = uint32_t(c);

  // Union touching cells: half of the 26 neighbour offsets suffices (each touching pair is met
  // from one of its two cells); yaw wraps around.
  for (size_t c = 0; c < cells; ++c) {
    const int64_t key = sc.cell_key[c];
    const int64_t it = key % n_yaw, rest = key / n_yaw;
    const int64_t iy = rest % (2 * kCellBias) - kCellBias, ix = rest / (2 * kCellBias) - kCellBias;
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dt = -1; dt <= 1; ++dt) {
          if (dx == 0 && (dy < 0 || (dy == 0 && dt <= 0))) continue;
          const int64_t nt = ((it + dt) % n_yaw + n_yaw) % n_yaw;
          const int64_t nk = makeKey(ix + dx, iy + dy, nt);
          const auto found = std::lower_bound(sc.cell_key.begin(), sc.cell_key.end(), nk);
          if (found != sc.cell_key.end() && *found == nk)
            unite(sc.parent, uint32_t(c), uint32_t(found - sc.cell_key.begin()));
        }
  }

  // Sums per cluster (indexed by root cell).
  sc.clusters.assign(cells, EstimateScratch::Cluster{0, 0, 0, 0, 0, 0, 0});
  for (size_t c = 0; c < cells; ++c) {
    const uint32_t root = findRoot(sc.parent, uint32_t(c));
    EstimateScratch::Cluster& cl = sc.clusters[root];
    cl.root = root;
    for (uint32_t k = sc.cell_begin[c]; k < sc.cell_begin[c + 1]; ++k) {
      const uint32_t i = sc.keyed[k].second;
      const double wi = sc.w[i];
      double s, co;
      sinCos(wrapAngle(p.yaw[i]), s, co);
      cl.w += wi;
      cl.sx += wi * p.x[i];
      cl.sy += wi * p.y[i];
      cl.sc += wi * co;
      cl.ss += wi * s;
      cl.n += 1;
    }
  }
  // Compact to the roots, heaviest first (ties: lower root).
  size_t count = 0;
  for (size_t c = 0; c < cells; ++c)
    if (sc.clusters[c].n > 0 && sc.clusters[c].root == c) sc.clusters[count++] = sc.clusters[c];
  sc.clusters.resize(count);
  std::sort(sc.clusters.begin(), sc.clusters.end(),
            [](const auto& a, const auto& b) { return a.w != b.w ? a.w > b.w : a.root < b.root; });
  const size_t reported = std::min(count, size_t(params.max_modes));
  sc.cluster_index.assign(cells, UINT32_MAX);
  for (size_t k = 0; k < reported; ++k) sc.cluster_index[sc.clusters[k].root] = uint32_t(k);

  out.modes.resize(reported);
  out.clusters = count;
  for (size_t k = 0; k < reported; ++k) {
    const auto& cl = sc.clusters[k];
    PoseMode& mode = out.modes[k];
    mode.weight = cl.w;
    mode.particles = cl.n;
    const double wn = cl.w > 0.0 ? cl.w : 1.0;
    mode.mean = {cl.sx / wn, cl.sy / wn, wrapAngle(std::atan2(cl.ss, cl.sc))};
    mode.covariance.setZero();
  }
  // Covariances of the reported modes (yaw residuals wrapped around the circular mean).
  for (size_t c = 0; c < cells; ++c) {
    const uint32_t k = sc.cluster_index[findRoot(sc.parent, uint32_t(c))];
    if (k == UINT32_MAX) continue;
    PoseMode& mode = out.modes[k];
    for (uint32_t q = sc.cell_begin[c]; q < sc.cell_begin[c + 1]; ++q) {
      const uint32_t i = sc.keyed[q].second;
      const Vector3 d(p.x[i] - mode.mean.x, p.y[i] - mode.mean.y, wrapAngle(p.yaw[i] - mode.mean.yaw));
      mode.covariance += sc.w[i] * d * d.transpose();
    }
  }
  for (PoseMode& mode : out.modes)
    if (mode.weight > 0.0) mode.covariance /= mode.weight;
  out.pose = out.modes.front().mean;
  out.covariance = out.modes.front().covariance;
}

}  // namespace flsim
