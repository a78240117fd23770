#include "flsim/sonar/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "flsim/util/fast_math.h"
#include "flsim/util/hash.h"
#include "flsim/util/prefetch.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace flsim {
namespace {

constexpr int kPacket = 16;
constexpr int kSectorBeams = 16;  // beams per unit of work

std::atomic<bool> scalar_hit_table{false};  // SonarRenderer::setScalarHitTableForTesting

// 16 floats in one (GCC/Clang) vector: one AVX-512 register, two AVX ones.
using Vec16 = float __attribute__((vector_size(64)));
using Vec16i = int32_t __attribute__((vector_size(64)));
using Vec16u = uint32_t __attribute__((vector_size(64)));
using Vec16s = uint16_t __attribute__((vector_size(32)));
// Before a loop whose arrays do not overlap (the compiler cannot prove it of local pointers,
// and too many pairs to check at run time keep it from vectorising).
#if defined(__clang__)
#define FLSIM_INDEPENDENT_ITERATIONS _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define FLSIM_INDEPENDENT_ITERATIONS _Pragma("GCC ivdep")
#else
#define FLSIM_INDEPENDENT_ITERATIONS
#endif

template <typename V, typename T>
V load(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <typename V, typename T>
void store(T* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}

// Scratch of formBeam: the beam's hits in [min range, max range) in ray order, a field to an
// array (so shading works on whole vectors of hits), and every ray's hit distance and surface.
struct HitTable {
  AlignedVector<float> ray_t;        // [ray] hit distance
  AlignedVector<int32_t> ray_geom;   // [ray] geometry hit, -1 none
  AlignedVector<int32_t> ray, geom;  // [hit] its ray, and geometry
  AlignedVector<float> t, nx, ny, nz, dx, dy, dz, px, py, pz, sx, sy, nd, cos_i;
  // The hit's ray's: weight and cos(elevation) from the ray table, and its unit elevation and
  // azimuth tangents in the map frame.
  AlignedVector<float> weight, cos_el, ex, ey, ez, ax, ay, az;
  AlignedVector<int32_t> textured;                       // -1 textured surface (seabed), 0 not
  AlignedVector<float> reflectivity, specular, inv_two_s2, lobe;
  AlignedVector<uint16_t> instance;
  AlignedVector<float> energy, lo, hi;  // echo energy and range footprint
  AlignedVector<uint32_t> key;          // speckle key
  void resize(size_t rays) {
    for (auto* v : {&ray_t, &t,  &nx,     &ny,  &nz,    &dx,           &dy,       &dz,         &px,   &py,
                    &pz,    &sx, &sy,     &nd,  &cos_i, &reflectivity, &specular, &inv_two_s2, &lobe, &energy,
                    &lo,    &hi, &weight, &cos_el, &ex, &ey, &ez, &ax, &ay, &az})
      v->resize(rays);
    for (auto* v : {&ray_geom, &ray, &geom, &textured}) v->resize(rays);
    instance.resize(rays);
    key.resize(rays);
  }
};

// One-way intensity pattern of a uniform line aperture whose -3 dB full width is `width`.
double aperturePattern(double angle, double width) {
  const double x = 0.44295 * angle / (width / 2);  // sinc^2(0.443) = 0.5
  if (std::abs(x) < 1e-9) return 1.0;
  const double s = std::sin(kPi * x) / (kPi * x);
  return s * s;
}

}  // namespace

SonarRenderer::SonarRenderer(const RayScene& scene, const SonarConfig& config, const WaterSpec& water, double depth_m)
    : scene_(scene), config_(config) {
  config_.validate();
  projection_ = ProjectionModel(config_);
  bearings_ = config_.bearings();
  bins_ = config_.numRangeBins();
  const int B = config_.num_beams, E = config_.elevation_rays, S = config_.subbeam_rays;
  rays_per_beam_ = E * S;
  absorption_db_per_m_ = water.absorptionDbPerM(config_.frequency_hz, depth_m);

  // Ray table. Sub-beam rays tile the beam's azimuth extent; elevation rays tile the aperture.
  for (auto* v : {&cos_el_, &sin_el_, &ray_weight_}) v->resize(size_t(rays_per_beam_));
  for (auto* v : {&hx_, &hy_}) v->resize(size_t(B) * S);
  beam_dtheta_.resize(size_t(B));
  ray_column_edge_.resize(size_t(rays_per_beam_));
  for (int r = 0; r < rays_per_beam_; ++r)
    ray_column_edge_[size_t(r)] = uint8_t((r % E == 0 ? 1 : 0) | (r % E == E - 1 ? 2 : 0));
  const double ap = config_.vertical_aperture_rad;
  dphi_ = float(ap / E);
  for (int s = 0; s < S; ++s)
    for (int k = 0; k < E; ++k) {
      const double phi = -ap / 2 + (k + 0.5) * ap / E;
      const size_t r = size_t(s) * E + k;
      cos_el_[r] = float(std::cos(phi));
      sin_el_[r] = float(std::sin(phi));
      const double one_way = config_.imaging.elevation_pattern ? aperturePattern(phi, ap) : 1.0;
      // Normalised so the result does not depend on the number of rays: 64 rays of weight 1.
      ray_weight_[r] = float(one_way * one_way * 64.0 / (E * S));
    }
  for (int b = 0; b < B; ++b) {
    double width;
    if (B == 1)
      width = config_.horizontal_fov_rad;
    else if (b == 0)
      width = bearings_[1] - bearings_[0];
    else if (b == B - 1)
      width = bearings_[size_t(B) - 1] - bearings_[size_t(B) - 2];
    else
      width = 0.5 * (bearings_[size_t(b) + 1] - bearings_[size_t(b) - 1]);
    beam_dtheta_[size_t(b)] = float(width / S);
    for (int s = 0; s < S; ++s) {
      const double theta = bearings_[size_t(b)] + ((s + 0.5) / S - 0.5) * width;
      hx_[size_t(b) * S + size_t(s)] = float(std::cos(theta));
      hy_[size_t(b) * S + size_t(s)] = float(std::sin(theta));
    }
  }

  const SonarImaging& im = config_.imaging;
  const double res = config_.range_resolution_m;
  loss_.resize(size_t(bins_));
  tvg_.resize(size_t(bins_));
  for (int k = 0; k < bins_; ++k) {
    const double R = std::max(0.1, (k + 0.5) * res);
    const double absorption = std::pow(10.0, -2.0 * absorption_db_per_m_ * R / 10.0);
    loss_[size_t(k)] = float(im.spreading_loss ? absorption / (R * R) : 1.0);
    tvg_[size_t(k)] = float(im.tvg ? std::pow(R, im.tvg_spreading_exponent) / absorption : 1.0);
    if ((k + 0.5) * res < config_.min_range_m) tvg_[size_t(k)] = 0.0f;  // blanked, as the sensor does
  }

  // Azimuth kernel: Gaussian main lobe (two-way -3 dB width = beamwidth), energy preserving.
  const double mean_spacing = B > 1 ? (bearings_.back() - bearings_.front()) / (B - 1) : config_.horizontal_fov_rad;
  if (im.azimuth_leakage) {
    const double sigma = im.azimuth_beamwidth_rad / 2.35482 / mean_spacing;
    const int K = std::max(1, int(std::ceil(3.0 * sigma)));
    kernel_.resize(size_t(2 * K + 1));
    double sum = 0.0;
    for (int d = -K; d <= K; ++d) sum += kernel_[size_t(d + K)] = float(std::exp(-0.5 * d * d / (sigma * sigma)));
    for (auto& w : kernel_) w = float(w / sum);
    sidelobe_floor_ = float(std::pow(10.0, im.sidelobe_db / 10.0) * kernel_[size_t(K)]);
  } else {
    kernel_ = {1.0f};
  }

  compress_lut_.resize(4096);
  for (size_t i = 0; i < compress_lut_.size(); ++i)
    compress_lut_[i] = uint8_t(std::lround(255.0 * std::pow(double(i) / 4095.0, im.gamma)));

  // Sectors of kSectorBeams beams: the unit of work of every stage of render().
  const int sectors = (B + kSectorBeams - 1) / kSectorBeams;
  sector_begin_.resize(size_t(sectors) + 1);
  for (int s = 0; s <= sectors; ++s) sector_begin_[size_t(s)] = int(long(s) * B / sectors);
  remap_ = FanRemap(projection_, bearings_, bins_, res, sector_begin_);

  // The three stages of a frame over the sectors (form, leak, gather) and what each reads of the
  // stage before: the leakage of a sector the echo (and sector sums) of the beams its kernel
  // and side-lobe window reach, the gather the polar cells of the beams its pixels sample
  // (those cells' instance and range come from the form stage, done before their leakage).
  const auto sectorOf = [&](int beam) {
    return int(std::upper_bound(sector_begin_.begin(), sector_begin_.end(), beam) - sector_begin_.begin()) - 1;
  };
  const int reach = std::max(int(kernel_.size() / 2), im.azimuth_leakage ? im.sidelobe_beams : 0);
  std::vector<std::vector<std::pair<int, int>>> reads(2, std::vector<std::pair<int, int>>(size_t(sectors)));
  for (int s = 0; s < sectors; ++s) {
    reads[0][size_t(s)] = {sectorOf(std::max(0, sector_begin_[size_t(s)] - reach)),
                           sectorOf(std::min(B - 1, sector_begin_[size_t(s) + 1] - 1 + reach))};
    const auto [lo, hi] = remap_.beamsRead(s);
    reads[1][size_t(s)] = lo <= hi ? std::pair<int, int>{sectorOf(lo), sectorOf(hi)} : std::pair<int, int>{0, -1};
  }
  pipeline_ = StagePipeline(sectors, std::move(reads));
}

void SonarRenderer::setScalarHitTableForTesting(bool on) {
  scalar_hit_table.store(on);
}

// A packet's rays' unit elevation tangents (upward) and azimuth tangents (to port) in the map
// frame, by lane.
struct SonarRenderer::PacketTangents {
  alignas(64) float ex[kPacket], ey[kPacket], ez[kPacket], ax[kPacket], ay[kPacket], az[kPacket];
};

template <typename PacketFn>
void SonarRenderer::castBeam(int beam, const Eigen::Matrix3f& R, const Eigen::Vector3f& o, PacketFn&& on_packet) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const float tfar = float(config_.max_range_m);
  RTCRayHit16 rh;
  alignas(64) int valid[kPacket];
  // The packet's constant fields, set once. Embree writes only tfar and the hit, and only on a
  // hit: tfar and the hit ids are reset for every packet with the directions, and the normal
  // is set here so a lane that missed holds a value (the vector path loads every lane).
  for (int l = 0; l < kPacket; ++l) {
    rh.hit.Ng_x[l] = rh.hit.Ng_y[l] = rh.hit.Ng_z[l] = 0.0f;
    rh.ray.org_x[l] = o.x();
    rh.ray.org_y[l] = o.y();
    rh.ray.org_z[l] = o.z();
    rh.ray.tnear[l] = 0.0f;
    rh.ray.time[l] = 0.0f;
    rh.ray.mask[l] = 0xffffffffu;
    rh.ray.id[l] = unsigned(l);
    rh.ray.flags[l] = 0;
  }
  const float* __restrict cos_el = cos_el_.data();
  const float* __restrict sin_el = sin_el_.data();
  const int E = config_.elevation_rays, S = config_.subbeam_rays;
  // The sonar's axes in the map frame.
  const Vec16 Xx = Vec16{} + R(0, 0), Xy = Vec16{} + R(1, 0), Xz = Vec16{} + R(2, 0);
  const Vec16 Yx = Vec16{} + R(0, 1), Yy = Vec16{} + R(1, 1), Yz = Vec16{} + R(2, 1);
  const Vec16 Zx = Vec16{} + R(0, 2), Zy = Vec16{} + R(1, 2), Zz = Vec16{} + R(2, 2);
  PacketTangents tangents;
  for (int r0 = 0; r0 < rays_per_beam_; r0 += kPacket) {
    const int count = std::min(kPacket, rays_per_beam_ - r0);
    // The packet's elevations and bearings (the last lanes of a partial packet repeat its first
    // ray, masked off), and its rays' directions and tangents in the map frame, on vectors.
    Vec16 c, s, hx, hy;
    if (count == kPacket) {
      c = load<Vec16>(cos_el + r0), s = load<Vec16>(sin_el + r0);
      std::fill_n(valid, kPacket, -1);
    } else {
      for (int l = 0; l < kPacket; ++l) {
        const bool on = l < count;
        valid[l] = on ? -1 : 0;
        const int i = on ? r0 + l : r0;
        c[l] = cos_el[i], s[l] = sin_el[i];
      }
    }
    if (S == 1) {
      hx = Vec16{} + hx_[size_t(beam)], hy = Vec16{} + hy_[size_t(beam)];
    } else {  // each lane's sub-beam's
      for (int l = 0; l < kPacket; ++l) {
        const size_t sub = size_t(beam) * S + size_t(l < count ? r0 + l : r0) / size_t(E);
        hx[l] = hx_[sub], hy[l] = hy_[sub];
      }
    }
    const Vec16 ux = hx * Xx + hy * Yx, uy = hx * Xy + hy * Yy, uz = hx * Xz + hy * Yz;  // h
    store(rh.ray.dir_x, c * ux + s * Zx);
    store(rh.ray.dir_y, c * uy + s * Zy);
    store(rh.ray.dir_z, c * uz + s * Zz);
    // The tangents only for a caller that takes them (the bare cast does not: it is the baseline).
    constexpr bool kWantsTangents = std::is_invocable_v<PacketFn, int, int, const RTCRayHit16&, const PacketTangents&>;
    if constexpr (kWantsTangents) {
      store(tangents.ex, c * Zx - s * ux);
      store(tangents.ey, c * Zy - s * uy);
      store(tangents.ez, c * Zz - s * uz);
      store(tangents.ax, hx * Yx - hy * Xx);
      store(tangents.ay, hx * Yy - hy * Xy);
      store(tangents.az, hx * Yz - hy * Xz);
    }
    std::fill_n(rh.ray.tfar, kPacket, tfar);
    std::fill_n(rh.hit.geomID, kPacket, RTC_INVALID_GEOMETRY_ID);
    std::fill_n(rh.hit.instID[0], kPacket, RTC_INVALID_GEOMETRY_ID);
    rtcIntersect16(valid, scene_.handle(), &ctx, &rh);
    if constexpr (kWantsTangents)
      on_packet(r0, count, rh, tangents);
    else
      on_packet(r0, count, rh);
  }
}

long SonarRenderer::castOnly(const Isometry3& X_MS) const {
  const Eigen::Matrix3f R = X_MS.linear().cast<float>();
  const Eigen::Vector3f o = X_MS.translation().cast<float>();
  std::vector<long> hits(size_t(config_.num_beams), 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, config_.num_beams, 4), [&](const tbb::blocked_range<int>& r) {
    for (int b = r.begin(); b != r.end(); ++b) {
      long h = 0;
      castBeam(b, R, o, [&](int, int count, const RTCRayHit16& rh) {
        for (int l = 0; l < count; ++l) h += rh.hit.geomID[l] != RTC_INVALID_GEOMETRY_ID;
      });
      hits[size_t(b)] = h;
    }
  });
  long total = 0;
  for (long h : hits) total += h;
  return total;
}

void SonarRenderer::formBeam(int beam, const Eigen::Matrix3f& R, const Eigen::Vector3f& o, uint64_t seed,
                             uint64_t frame_index, SonarFrame& f, float* __restrict sector_sum) const {
  const size_t row = size_t(beam) * bins_;
  // The beam's echo, instance and range are deposited straight into the frame's rows, which are
  // 0 outside the beam's echo extent of the last render (SonarFrame::polar_rows_known): only
  // that extent is cleared. The strongest deposit per bin and its speckle key are kept in
  // per-thread rows that stay in L1, padded so the deposit can work in whole vectors past the
  // last bin. (The copies of per-thread rows to the frame that this replaces cost 2 % of a frame.)
  constexpr int kPad = 16;
  thread_local AlignedVector<float> peak_row;
  thread_local AlignedVector<uint32_t> key_row;
  // Only bins [dirty_lo, dirty_hi) of the peak row were written by this thread's last beam: the
  // rest is still 0.
  thread_local int dirty_lo = 0, dirty_hi = 0;
  const size_t padded = size_t(bins_) + kPad;
  if (peak_row.size() != padded) {
    peak_row.assign(padded, 0.0f);
    key_row.resize(padded);  // bins without a deposit keep stale keys: their echo is 0
  } else if (dirty_lo < dirty_hi) {
    std::fill_n(peak_row.begin() + dirty_lo, size_t(dirty_hi - dirty_lo), 0.0f);
  }
  float* __restrict echo = &f.echo[row];
  float* __restrict peak = peak_row.data();
  uint16_t* __restrict inst = &f.polar_instance[row];
  const bool ranges = f.with_ranges;  // (else the range row is not there)
  float* __restrict range = ranges ? f.polar_range.data() + row : nullptr;
  uint32_t* __restrict keys = key_row.data();
  {
    const int lo = f.echo_lo[size_t(beam)], hi = f.echo_hi[size_t(beam)];
    if (lo < hi) {
      std::fill(echo + lo, echo + hi, 0.0f);
      std::fill(inst + lo, inst + hi, uint16_t(0));
      if (ranges) std::fill(range + lo, range + hi, 0.0f);
    }
  }

  const SonarImaging& im = config_.imaging;
  const float inv_res = float(1.0 / config_.range_resolution_m);
  const float rmin = float(config_.min_range_m), rmax = float(config_.max_range_m);
  const float dtheta = beam_dtheta_[size_t(beam)];
  const float max_fp = float(im.max_footprint_m);
  const float max_fp_asset = float(std::min(im.max_footprint_m, im.max_asset_footprint_m));
  const float inv_cell = float(1.0 / im.speckle_cell_m);
  const float half_c = std::cos(0.5f * dphi_), half_s = std::sin(0.5f * dphi_);
  const SeabedTexture& texture = scene_.seabedTexture();

  // Pass 1: shade every hit of the beam in range, in ray order, in the per-thread hit table:
  // first the raw hits, then the seabed slopes of all of them (independent lookups into a
  // texture far larger than the cache, so issued back to back they overlap), then the shading,
  // one field per array so it runs on whole vectors of hits. Every ray's hit distance and
  // surface are kept too: they bound the neighbours' footprints.
  thread_local HitTable ht;
  ht.resize(size_t(rays_per_beam_) + kPacket);
  [[maybe_unused]] const bool scalar_hits = scalar_hit_table.load(std::memory_order_relaxed);
  int n_hits = 0;
  castBeam(beam, R, o, [&](int r0, int count, const RTCRayHit16& rh, const PacketTangents& tangent) {
    const int j0 = n_hits;
    int32_t* __restrict ray_geom = ht.ray_geom.data() + r0;
    float* __restrict ray_t = ht.ray_t.data() + r0;
#if defined(__AVX512F__)
    if (!scalar_hits) {
      // On vectors: every lane's distance and surface by ray (a miss keeps tfar and the invalid
      // id, -1), and the hits in range appended in ray order by compressing the lanes (the table
      // has kPacket spare entries for the whole-vector stores).
      const __mmask16 lanes = _cvtu32_mask16((1U << count) - 1U);
      const __m512i geom = _mm512_loadu_si512(rh.hit.geomID);
      const __m512 t = _mm512_loadu_ps(rh.ray.tfar);
      _mm512_mask_storeu_ps(ray_t, lanes, t);
      _mm512_mask_storeu_epi32(ray_geom, lanes, geom);
      const __mmask16 hit = _mm512_mask_cmpneq_epi32_mask(lanes, geom, _mm512_set1_epi32(-1));
      const __mmask16 in = _mm512_mask_cmp_ps_mask(_mm512_mask_cmp_ps_mask(hit, t, _mm512_set1_ps(rmin), _CMP_GE_OQ), t,
                                                   _mm512_set1_ps(rmax), _CMP_LT_OQ);
      const auto put = [&](AlignedVector<float>& v, __m512 x) {
        _mm512_storeu_ps(v.data() + j0, _mm512_maskz_compress_ps(in, x));
      };
      const auto puti = [&](AlignedVector<int32_t>& v, __m512i x) {
        _mm512_storeu_si512(v.data() + j0, _mm512_maskz_compress_epi32(in, x));
      };
      const __m512 dxv = _mm512_loadu_ps(rh.ray.dir_x), dyv = _mm512_loadu_ps(rh.ray.dir_y),
                   dzv = _mm512_loadu_ps(rh.ray.dir_z);
      puti(ht.ray, _mm512_add_epi32(_mm512_set1_epi32(r0),
                                    _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)));
      puti(ht.geom, geom);
      put(ht.t, t);
      put(ht.nx, _mm512_loadu_ps(rh.hit.Ng_x));
      put(ht.ny, _mm512_loadu_ps(rh.hit.Ng_y));
      put(ht.nz, _mm512_loadu_ps(rh.hit.Ng_z));
      put(ht.dx, dxv);
      put(ht.dy, dyv);
      put(ht.dz, dzv);
      // o + t d fused, in both paths (so they agree whatever the compiler's contraction setting).
      put(ht.px, _mm512_fmadd_ps(t, dxv, _mm512_set1_ps(o.x())));
      put(ht.py, _mm512_fmadd_ps(t, dyv, _mm512_set1_ps(o.y())));
      put(ht.pz, _mm512_fmadd_ps(t, dzv, _mm512_set1_ps(o.z())));
      // The rays' table entries and tangents, by hit: the shading then loads them as vectors.
      put(ht.weight, _mm512_maskz_loadu_ps(lanes, ray_weight_.data() + r0));
      put(ht.cos_el, _mm512_maskz_loadu_ps(lanes, cos_el_.data() + r0));
      put(ht.ex, _mm512_load_ps(tangent.ex));
      put(ht.ey, _mm512_load_ps(tangent.ey));
      put(ht.ez, _mm512_load_ps(tangent.ez));
      put(ht.ax, _mm512_load_ps(tangent.ax));
      put(ht.ay, _mm512_load_ps(tangent.ay));
      put(ht.az, _mm512_load_ps(tangent.az));
      n_hits += __builtin_popcount(unsigned(in));
    } else  // hit by hit: the definition the vector path must equal (and the path without AVX-512)
#endif
      for (int l = 0; l < count; ++l) {
        ray_t[l] = rh.ray.tfar[l];
        ray_geom[l] = int32_t(rh.hit.geomID[l]);
        if (rh.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID) continue;
        const float t = rh.ray.tfar[l];
        if (!(t >= rmin && t < rmax)) continue;  // as the vector path's ordered comparisons
        const size_t j = size_t(n_hits++);
        ht.ray[j] = r0 + l;
        ht.geom[j] = int32_t(rh.hit.geomID[l]);
        ht.t[j] = t;
        ht.nx[j] = rh.hit.Ng_x[l], ht.ny[j] = rh.hit.Ng_y[l], ht.nz[j] = rh.hit.Ng_z[l];
        const float dx = rh.ray.dir_x[l], dy = rh.ray.dir_y[l], dz = rh.ray.dir_z[l];
        ht.dx[j] = dx, ht.dy[j] = dy, ht.dz[j] = dz;
        ht.px[j] = std::fma(t, dx, o.x()), ht.py[j] = std::fma(t, dy, o.y()), ht.pz[j] = std::fma(t, dz, o.z());
        ht.weight[j] = ray_weight_[size_t(r0 + l)];
        ht.cos_el[j] = cos_el_[size_t(r0 + l)];
        ht.ex[j] = tangent.ex[l], ht.ey[j] = tangent.ey[l], ht.ez[j] = tangent.ez[l];
        ht.ax[j] = tangent.ax[l], ht.ay[j] = tangent.ay[l], ht.az[j] = tangent.az[l];
      }
    // The surfaces' properties.
    for (int j = j0; j < n_hits; ++j) {
      const SurfaceInfo& surf = scene_.surface(unsigned(ht.geom[size_t(j)]));
      ht.textured[size_t(j)] = surf.textured ? -1 : 0;
      ht.reflectivity[size_t(j)] = surf.reflectivity;
      ht.specular[size_t(j)] = surf.specular;
      ht.inv_two_s2[size_t(j)] = surf.inv_two_s2;
      ht.instance[size_t(j)] = surf.instance_id;
    }
  });
  const int n = n_hits;
  texture.slopes(n, ht.px.data(), ht.py.data(), ht.textured.data(), ht.sx.data(), ht.sy.data());
  {
    // The table's fields as arrays (they do not overlap), and the ray table's at this beam.
    float* __restrict nxs = ht.nx.data();
    float* __restrict nys = ht.ny.data();
    float* __restrict nzs = ht.nz.data();
    float* __restrict nds = ht.nd.data();
    float* __restrict coss = ht.cos_i.data();
    float* __restrict lobe = ht.lobe.data();
    float* __restrict energy = ht.energy.data();
    float* __restrict los = ht.lo.data();
    float* __restrict his = ht.hi.data();
    const float* __restrict sxs = ht.sx.data();
    const float* __restrict sys = ht.sy.data();
    const float* __restrict dxs = ht.dx.data();
    const float* __restrict dys = ht.dy.data();
    const float* __restrict dzs = ht.dz.data();
    const float* __restrict ts = ht.t.data();
    const float* __restrict refl = ht.reflectivity.data();
    const float* __restrict spec = ht.specular.data();
    const float* __restrict inv_two_s2 = ht.inv_two_s2.data();
    const int32_t* __restrict textured = ht.textured.data();
    const float* __restrict weight = ht.weight.data();
    const float* __restrict loss = loss_.data();
    const float* __restrict cos_el = ht.cos_el.data();
    const float* __restrict exs = ht.ex.data();
    const float* __restrict eys = ht.ey.data();
    const float* __restrict ezs = ht.ez.data();
    const float* __restrict axs = ht.ax.data();
    const float* __restrict ays = ht.ay.data();
    const float* __restrict azs = ht.az.data();
    // Unit normal (perturbed by the relief on the seabed) and its incidence on the ray.
    FLSIM_INDEPENDENT_ITERATIONS
    for (int j = 0; j < n; ++j) {
      float nx = nxs[j], ny = nys[j], nz = nzs[j];
      float inv = 1.0f / std::sqrt(nx * nx + ny * ny + nz * nz);
      nx *= inv, ny *= inv, nz *= inv;
      const float sgn = nz >= 0.0f ? 1.0f : -1.0f;
      float px = nx - sgn * sxs[j], py = ny - sgn * sys[j];
      const float pinv = 1.0f / std::sqrt(px * px + py * py + nz * nz);
      px *= pinv, py *= pinv;
      const float pz = nz * pinv;
      nx = textured[j] ? px : nx, ny = textured[j] ? py : ny, nz = textured[j] ? pz : nz;
      nxs[j] = nx, nys[j] = ny, nzs[j] = nz;
      const float nd = nx * dxs[j] + ny * dys[j] + nz * dzs[j];
      nds[j] = nd;
      coss[j] = std::max(std::abs(nd), 1e-3f);
    }
    // The specular lobe, where there is one (assets): a libm call, so a loop of its own.
    for (int j = 0; j < n; ++j) {
      lobe[j] = 0.0f;
      if (im.incidence && spec[j] > 0.0f) {
        const float cos_i = coss[j];
        const float tan2 = (1.0f - cos_i * cos_i) / (cos_i * cos_i);
        lobe[j] = std::exp(-tan2 * inv_two_s2[j]);
      }
    }
    // Echo energy and range footprint.
    const int last_bin = bins_ - 1;
    // One loop per combination of the options (a branch on an option inside would keep it from
    // vectorising).
    const auto shade = [&](auto incidence, auto spreading) {
      FLSIM_INDEPENDENT_ITERATIONS
      for (int j = 0; j < n; ++j) {
        const float t = ts[j], nx = nxs[j], ny = nys[j], nz = nzs[j], nd = nds[j], cos_i = coss[j];
        float e = refl[j] * weight[j];
        if constexpr (decltype(incidence)::value) {
          float term = (1.0f - spec[j]) * cos_i;
          term += spec[j] * lobe[j];  // 0 without a lobe
          e *= term;
        }
        energy[j] = e * loss[std::min(int(t * inv_res), last_bin)];
        float lo = t, hi = t;
        if constexpr (decltype(spreading)::value) {
          // Edges of the ray's elevation extent on the local tangent plane: the rays at phi +-
          // dphi/2 meet the plane n.x = n.p at R (n.d) / (n.d'), d' = d cos(dphi/2) -+ e_phi
          // sin(dphi/2).
          const float ne = nx * exs[j] + ny * eys[j] + nz * ezs[j];
          const float a = nd * half_c - ne * half_s, b = nd * half_c + ne * half_s;
          const float ra = a * nd > 1e-9f ? t * nd / a : t + max_fp;
          const float rb = b * nd > 1e-9f ? t * nd / b : t + max_fp;
          // Assets are small and made of many parts: a grazed face must not smear far in range.
          const float cap = textured[j] ? max_fp : max_fp_asset;
          lo = std::max(std::min(ra, rb), t - cap);
          hi = std::min(std::max(ra, rb), t + cap);
          // Azimuth extent (small: one sub-beam), linearised.
          const float na = nx * axs[j] + ny * ays[j] + nz * azs[j];
          const float daz = 0.5f * t * dtheta * cos_el[j] * std::abs(na) / cos_i;
          lo -= daz;
          hi += daz;
        }
        los[j] = lo;
        his[j] = hi;
      }
    };
    const std::true_type on;
    const std::false_type off;
    if (im.incidence && im.footprint_spreading)
      shade(on, on);
    else if (im.incidence)
      shade(on, off);
    else if (im.footprint_spreading)
      shade(off, on);
    else
      shade(off, off);
  }
  if (im.speckle == SpeckleModel::kOff) {
    std::fill_n(ht.key.begin(), n, 0U);
  } else if (im.speckle_mode == SpeckleMode::kScatterer) {
    // The scatterer key: a hash of the map-frame cell the ray hit (static scene -> static
    // speckle), or of the frame and ray in per-frame mode.
    for (int j = 0; j < n; ++j)
      ht.key[size_t(j)] = uint32_t(hashKeys(seed, uint64_t(ht.geom[size_t(j)]),
                                            hashKeys(uint64_t(int64_t(std::floor(ht.px[size_t(j)] * inv_cell))),
                                                     uint64_t(int64_t(std::floor(ht.py[size_t(j)] * inv_cell))),
                                                     uint64_t(int64_t(std::floor(ht.pz[size_t(j)] * inv_cell))))));
  } else {
    for (int j = 0; j < n; ++j)
      ht.key[size_t(j)] = uint32_t(hashKeys(seed, frame_index, uint64_t(beam), uint64_t(ht.ray[size_t(j)])));
  }

  // Pass 2: deposit each echo over its range footprint. Where an elevation neighbour hit a
  // different surface (an edge: a pipe in front of the seabed), the footprint stops halfway to
  // that neighbour's range, so an echo does not bleed past the end of the object that made it.
  const float fbins = float(bins_);
  int k_lo = bins_, k_hi = 0;  // bins any echo was deposited in (speckle is only drawn there)
  for (int j = 0; j < n; ++j) {
    const int r = ht.ray[size_t(j)];
    const float t_hit = ht.t[size_t(j)];
    const int32_t geom = ht.geom[size_t(j)];
    float lo = ht.lo[size_t(j)], hi = ht.hi[size_t(j)];
    const int edges = ray_column_edge_[size_t(r)];
    for (int side = -1; side <= 1; side += 2) {
      if (edges & (side < 0 ? 1 : 2)) continue;  // the first or last ray of its elevation column
      const int32_t n_geom = ht.ray_geom[size_t(r + side)];
      if (n_geom == geom) continue;  // same surface: its footprint takes over where this one ends
      const float limit = n_geom < 0 ? t_hit + max_fp : 0.5f * (t_hit + ht.ray_t[size_t(r + side)]);
      if (limit > t_hit)
        hi = std::min(hi, std::max(limit, t_hit));
      else
        lo = std::max(lo, std::min(limit, t_hit));
    }
    float blo = lo * inv_res, bhi = hi * inv_res;
    if (bhi - blo < 1.0f) {  // narrower than a bin: a one-bin box, i.e. linear interpolation
      const float c = t_hit * inv_res;
      blo = c - 0.5f, bhi = c + 0.5f;
    }
    const float width = bhi - blo;
    blo = std::max(0.0f, blo);
    bhi = std::min(fbins, bhi);
    if (bhi <= blo) continue;
    const float density = ht.energy[size_t(j)] / width;
    const int k_end = std::min(bins_, int(std::ceil(bhi)));
    const int k_begin = int(blo);
    k_lo = std::min(k_lo, k_begin);
    k_hi = std::max(k_hi, k_end);
    // Whole vectors of 16 bins (most footprints are a few bins: a scalar loop's vector body
    // would rarely run), at multiples of 16 from the row's start: the next hit's footprint
    // mostly overlaps this one's, and a vector load that overlaps an earlier store only in part
    // cannot take its data from the store, so it would wait for the store to retire (at equal
    // offsets it does take it: frame -2 %). A bin outside the footprint overlaps it by <= 0,
    // clamped to 0: a zero deposit, which changes nothing. Selects, not branches, on the peak
    // test.
    const Vec16s instance = Vec16s{} + ht.instance[size_t(j)];
    const Vec16 t = Vec16{} + t_hit;
    const Vec16u key = Vec16u{} + ht.key[size_t(j)];
    const Vec16 lane = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    // The frame's rows end at the last bin (the next beam's row, perhaps another thread's, starts
    // there): a vector that would cross it is stored lane by lane.
    const auto deposit = [&](int b, auto whole) {
      const Vec16 lo_edge = float(b) + lane, hi_edge = lo_edge + 1.0f;
      const Vec16 from = lo_edge > blo ? lo_edge : Vec16{} + blo;
      const Vec16 to = hi_edge < bhi ? hi_edge : Vec16{} + bhi;
      const Vec16 overlap = to > from ? to - from : Vec16{};
      const Vec16 c = density * overlap;
      const Vec16 old_peak = load<Vec16>(peak + b);
      const Vec16i take = c > old_peak;
      store(peak + b, take ? c : old_peak);
      store(keys + b, take ? key : load<Vec16u>(keys + b));
      if constexpr (decltype(whole)::value) {
        store(echo + b, load<Vec16>(echo + b) + c);
        if (ranges) store(range + b, take ? t : load<Vec16>(range + b));
        const Vec16s take16 = __builtin_convertvector(take, Vec16s);
        store(inst + b, take16 ? instance : load<Vec16s>(inst + b));
      } else {
        for (int l = 0; l < bins_ - b; ++l) {
          echo[b + l] += c[l];
          if (!take[l]) continue;
          inst[b + l] = ht.instance[size_t(j)];
          if (ranges) range[b + l] = t_hit;
        }
      }
    };
    int b = k_begin & ~15;
    for (; b < k_end && b + 16 <= bins_; b += 16) deposit(b, std::true_type{});
    if (b < k_end) deposit(b, std::false_type{});
  }
  // Speckle: one multiplicative variate per range cell, drawn from the key of the cell's
  // strongest scatterer and the cell index (vectorises; the cells' sums stay put for a static
  // scene and decorrelate as the scatterers in them change). Bins outside [k_lo, k_hi) hold no
  // echo, and 0 times a variate stays 0.
  if (im.speckle == SpeckleModel::kExponential) {
    for (int k = k_lo; k < k_hi; ++k) echo[k] *= exponentialFromBits(streamBits(keys[k], uint32_t(k)));
  } else if (im.speckle == SpeckleModel::kRayleigh) {  // unit-mean Rayleigh: sqrt(4/pi Exp(1))
    for (int k = k_lo; k < k_hi; ++k)
      echo[k] *= std::sqrt(1.2732395f * exponentialFromBits(streamBits(keys[k], uint32_t(k))));
  }
  // The sector's sum, while the row is in L1 (outside [k_lo, k_hi) the row adds 0).
  if (sector_sum)
    for (int k = k_lo; k < k_hi; ++k) sector_sum[k] += echo[k];
  // The deposits wrote whole vectors from k_begin rounded down to a multiple of 16: up to 15
  // bins either side of [k_lo, k_hi) (past k_hi into the padding of the peak row). Outside
  // [k_lo, k_hi) they added 0 and kept the peak, key, range and instance, so the frame's rows
  // stay 0 there.
  dirty_lo = k_lo;
  dirty_hi = std::min(int(padded), k_hi + 15);
  f.echo_lo[size_t(beam)] = k_lo;
  f.echo_hi[size_t(beam)] = k_hi;
}

void SonarRenderer::leakAndCompress(int b0, int b1, uint64_t seed, uint64_t frame_index, SonarFrame& f) const {
  const SonarImaging& im = config_.imaging;
  const int B = config_.num_beams, K = int(kernel_.size() / 2), S = im.sidelobe_beams;
  const float noise_mean = im.noise ? float(std::pow(10.0, im.noise_db / 10.0)) : 0.0f;
  const float inv_dyn = float(1.0 / im.dynamic_range_db);
  const float offset = float(im.gain_db + im.dynamic_range_db);
  const float* __restrict tvg = tvg_.data();
  const uint8_t* __restrict lut = compress_lut_.data();
  // With gamma 1 the table is linear: lround(255 i / 4095) = floor((255 i + 2047) / 4095), as
  // 255 i + 2047.5 is never a multiple of 4095, and the float division is exact enough for
  // the floor (255 i + 2047 < 2^24, and a quotient below an integer stays below it).
  const bool linear = im.gamma == 1.0;
  const int n = bins_;  // a local: stores through int32_t* must not force reloads of a member
  // The side-lobe floor of beam b sums the echo of beams [b - S, b + S] (clipped): a window sum
  // started at b0 from whole-sector sums where it can, then slid beam by beam (restarted every
  // sector, so rounding does not build up and does not depend on how sectors meet threads).
  const bool floor_on = im.azimuth_leakage && S > 0;
  thread_local AlignedVector<float> window_row;
  float* __restrict window = nullptr;
  if (floor_on) {
    window_row.assign(size_t(n), 0.0f);
    window = window_row.data();
    const int lo = std::max(0, b0 - S), hi = std::min(B - 1, b0 + S);
    const auto addRow = [&](const float* __restrict src) {
      for (int k = 0; k < n; ++k) window[k] += src[k];
    };
    for (size_t t = 0; t + 1 < sector_begin_.size(); ++t) {
      const int first = sector_begin_[t], last = sector_begin_[t + 1] - 1;
      if (first >= lo && last <= hi)
        addRow(&f.sector_sums[t * size_t(n)]);
      else
        for (int bb = std::max(first, lo); bb <= std::min(last, hi); ++bb) addRow(&f.echo[size_t(bb) * n]);
    }
  }
  // Beam by beam within blocks of kBlock bins (not the other way round), so the block's echo of
  // the sector's beams and their kernel neighbours stays in L1 while it is read 2K + 1 times.
  // Where a row is known to be 0 (outside its beam's echo extent), adding it changes nothing:
  // those loads and sums are skipped, which leaves every result bit for bit as it was (a sum of
  // +0 terms is +0, and x + 0 = x - 0 = x). Below the seabed's first return most of a beam is
  // empty water.
  struct Beam {
    int tap_begin = 0, tap_end = 0;                      // its main-lobe taps in `taps`
    int tap_lo = 0, tap_hi = 0;                          // bins outside which all its taps' rows are 0
    const float* add = nullptr;                          // the row entering the window at this beam (or null)
    const float* sub = nullptr;                          // the row leaving it (or null)
    int add_lo = 0, add_hi = 0, sub_lo = 0, sub_hi = 0;  // their echo extents
    uint32_t noise_stream = 0;
  };
  struct Tap {
    float w;
    const float* row;
  };
  thread_local std::vector<Tap> taps;
  thread_local std::vector<Beam> beams;
  taps.clear();
  beams.clear();
  for (int b = b0; b < b1; ++b) {
    Beam beam;
    beam.tap_begin = int(taps.size());
    beam.tap_lo = n;
    for (int d = -K; d <= K; ++d)
      if (b + d >= 0 && b + d < B && f.echo_lo[size_t(b + d)] < f.echo_hi[size_t(b + d)]) {
        taps.push_back({kernel_[size_t(d + K)], &f.echo[size_t(b + d) * n]});
        beam.tap_lo = std::min(beam.tap_lo, f.echo_lo[size_t(b + d)]);
        beam.tap_hi = std::max(beam.tap_hi, f.echo_hi[size_t(b + d)]);
      }
    beam.tap_end = int(taps.size());
    const bool slide = floor_on && b > b0;
    if (slide && b + S < B) {
      beam.add = &f.echo[size_t(b + S) * n];
      beam.add_lo = f.echo_lo[size_t(b + S)], beam.add_hi = f.echo_hi[size_t(b + S)];
    }
    if (slide && b - S - 1 >= 0) {
      beam.sub = &f.echo[size_t(b - S - 1) * n];
      beam.sub_lo = f.echo_lo[size_t(b - S - 1)], beam.sub_hi = f.echo_hi[size_t(b - S - 1)];
    }
    beam.noise_stream = uint32_t(hashKeys(seed ^ 0x6e6f697365ULL, frame_index, uint64_t(b)));
    beams.push_back(beam);
  }
  const float floor_w = sidelobe_floor_;
  constexpr int kBlock = 128;
  for (int i0 = 0; i0 < n; i0 += kBlock) {
    const int m = std::min(kBlock, n - i0);
    for (int b = b0; b < b1; ++b) {
      const Beam& beam = beams[size_t(b - b0)];
      float* __restrict acc = &f.polar[size_t(b) * n + size_t(i0)];
      // Main lobe (a weighted sum of the neighbouring beams) plus the side-lobe floor (after the
      // window slides from b - 1 to b), 16 bins to a vector and 32 at a time, so the sums stay
      // in registers across the taps.
      int i = i0;
      const auto meets = [](int at, int lo, int hi) { return at < hi && at + 32 > lo; };
      for (; i + 32 <= i0 + m; i += 32) {
        Vec16 s0 = {}, s1 = {};
        if (meets(i, beam.tap_lo, beam.tap_hi))
          for (int j = beam.tap_begin; j < beam.tap_end; ++j) {
            const Tap& tap = taps[size_t(j)];
            s0 += tap.w * load<Vec16>(tap.row + i);
            s1 += tap.w * load<Vec16>(tap.row + i + 16);
          }
        if (floor_on) {
          Vec16 w0 = load<Vec16>(window + i), w1 = load<Vec16>(window + i + 16);
          if (beam.add && meets(i, beam.add_lo, beam.add_hi))
            w0 += load<Vec16>(beam.add + i), w1 += load<Vec16>(beam.add + i + 16);
          if (beam.sub && meets(i, beam.sub_lo, beam.sub_hi))
            w0 -= load<Vec16>(beam.sub + i), w1 -= load<Vec16>(beam.sub + i + 16);
          store(window + i, w0);
          store(window + i + 16, w1);
          s0 += floor_w * w0;
          s1 += floor_w * w1;
        }
        store(acc + (i - i0), s0);
        store(acc + (i - i0) + 16, s1);
      }
      for (; i < i0 + m; ++i) {
        float sum = 0.0f;
        for (int j = beam.tap_begin; j < beam.tap_end; ++j) sum += taps[size_t(j)].w * taps[size_t(j)].row[i];
        if (floor_on) {
          if (beam.add) window[i] += beam.add[i];
          if (beam.sub) window[i] -= beam.sub[i];
          sum += floor_w * window[i];
        }
        acc[i - i0] = sum;
      }
      // Receiver noise (before TVG, as in hardware), TVG, then log compression to 8 bit. Bins
      // below the minimum range have zero gain in the table, so these loops have no branch and
      // vectorise; the gamma table lookup is a separate gather.
      if (noise_mean > 0.0f)
        for (int k = 0; k < m; ++k)
          acc[k] += noise_mean * exponentialFromBits(streamBits(beam.noise_stream, uint32_t(i0 + k)));
      alignas(64) int32_t idx[kBlock];
      const float* __restrict g = tvg + i0;
      for (int k = 0; k < m; ++k) {
        const float I = acc[k] * g[k];
        acc[k] = I;
        const float db = 3.0103f * fastLog2(I > 1e-30f ? I : 1e-30f);
        float x = (db + offset) * inv_dyn;
        x = x < 0.0f ? 0.0f : x;
        x = x > 1.0f ? 1.0f : x;
        idx[k] = int32_t(x * 4095.0f);
      }
      uint8_t* __restrict out = &f.polar_u8[size_t(b) * n + size_t(i0)];
      if (linear) {  // the table's own values, lround(255 i / 4095), in arithmetic that vectorises
        // Times the reciprocal, not a division (the costliest step of the loop, and of this stage
        // 1 % of a frame): 255 i + 2047 is 7 modulo 15 and 4095 a multiple of 15, so the exact
        // quotient is never within 7 / 4095 of an integer, far beyond the product's rounding, and
        // the floor is the same.
        for (int k = 0; k < m; ++k) out[k] = uint8_t(float(255 * idx[k] + 2047) * (1.0f / 4095.0f));
      } else {
        for (int k = 0; k < m; ++k) out[k] = lut[idx[k]];
      }
    }
  }
}

void SonarRenderer::render(const Isometry3& X_MS, uint64_t seed, uint64_t frame_index, SonarFrame& f,
                           StageTimes* times) const {
  const int B = config_.num_beams;
  f.resize(B, bins_, int(projection_.width), int(projection_.height));
  const Eigen::Matrix3f R = X_MS.linear().cast<float>();
  const Eigen::Vector3f o = X_MS.translation().cast<float>();

  // The stages run without barriers (StagePipeline): each thread forms, leaks and gathers a
  // block of sectors of its own, so a sector's beams, their polar rows and its fan pixels stay
  // in one core's cache (a stage reading another core's rows ran 1.4x slower), and a sector
  // goes on to its next stage as soon as the sectors it reads are through this one.
  const bool sidelobes = config_.imaging.azimuth_leakage && config_.imaging.sidelobe_beams > 0;
  f.sector_sums.resize(size_t(remap_.sectors()) * bins_);
  if (!f.polar_rows_known || f.echo_lo.size() != size_t(B) || f.echo_hi.size() != size_t(B)) {
    std::fill(f.echo.begin(), f.echo.end(), 0.0f);
    std::fill(f.polar_instance.begin(), f.polar_instance.end(), uint16_t(0));
    std::fill(f.polar_range.begin(), f.polar_range.end(), 0.0f);
    f.echo_lo.assign(size_t(B), bins_);
    f.echo_hi.assign(size_t(B), 0);
  }
  f.polar_rows_known = false;  // until every beam is formed
  // The range maps: none without the request (nor what a render that threw left of them); with
  // it, kept from the last render that formed them, else started at 0 (so they are wherever
  // the frame knows its rows and fan are 0), and at their size whatever a caller did to them.
  if (!f.with_ranges) {
    f.polar_range.clear();
    f.fan_range.clear();
  } else if (!f.ranges_formed || !f.rangeMapsSized()) {
    f.polar_range.assign(f.polar.size(), 0.0f);
    f.fan_range.assign(f.fan.size(), 0.0f);
  }
  f.ranges_formed = false;  // until every sector is gathered
  remap_.prepare(f);
  double seconds[3] = {0.0, 0.0, 0.0};
  pipeline_.run(
      [&](int stage, int s) {
        const int b0 = sector_begin_[size_t(s)], b1 = sector_begin_[size_t(s) + 1];
        if (stage == 0) {
          // The sector's echo summed over its beams (in beam order), for the side-lobe windows.
          float* sum = sidelobes ? &f.sector_sums[size_t(s) * bins_] : nullptr;
          if (sum) std::fill_n(sum, bins_, 0.0f);
          for (int b = b0; b < b1; ++b) {
            // The next beam's rows over its last echo extent (what it clears and deposits in),
            // fetched while Embree casts this beam: since the last frame they have left this
            // core's cache, and a deposit that misses stalls the hits after it (frame -1.3 %).
            // Only within the sector: another thread may be forming the next sector.
            if (b + 1 < b1) {
              const size_t next = size_t(b + 1) * bins_;
              const int lo = f.echo_lo[size_t(b) + 1], hi = f.echo_hi[size_t(b) + 1];
              if (lo < hi) {
                prefetchForWrite(&f.echo[next + size_t(lo)], &f.echo[next + size_t(hi)]);
                prefetchForWrite(&f.polar_instance[next + size_t(lo)], &f.polar_instance[next + size_t(hi)]);
                if (f.with_ranges)
                  prefetchForWrite(&f.polar_range[next + size_t(lo)], &f.polar_range[next + size_t(hi)]);
              }
            }
            formBeam(b, R, o, seed, frame_index, f, sum);
          }
        } else if (stage == 1) {
          leakAndCompress(b0, b1, seed, frame_index, f);
        } else {
          remap_.gather(f, s);
        }
      },
      times ? seconds : nullptr);
  f.fan_zero_for = remap_.id();
  f.polar_rows_known = true;
  f.ranges_formed = f.with_ranges;
  if (times) {
    times->form_s += seconds[0];
    times->leak_s += seconds[1];
    times->gather_s += seconds[2];
  }
}

void SonarRenderer::formFanIntensity(SonarFrame& f) const {
  f.fan_intensity.resize(size_t(f.width) * f.height);
  remap_.bilinear(f.polar.data(), f.fan_intensity.data(), 0, f.height);
}

void SonarFrame::resize(int n_beams, int n_bins, int w, int h) {
  if (beams == n_beams && bins == n_bins && width == w && height == h && !polar.empty()) return;
  beams = n_beams, bins = n_bins, width = w, height = h;
  polar_rows_known = false;
  const size_t np = size_t(beams) * bins, nf = size_t(w) * h;
  polar.assign(np, 0.0f);
  polar_u8.assign(np, 0);
  polar_instance.assign(np, 0);
  polar_range.clear();  // (a render sizes the range maps if it forms them)
  echo.assign(np, 0.0f);
  fan.assign(nf, 0);
  fan_instance.assign(nf, 0);
  fan_range.clear();
  ranges_formed = false;
  fan_zero_for = 0;
}

}  // namespace flsim
