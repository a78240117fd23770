#include "flsim/scene/seabed_texture.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

#include "flsim/util/hash.h"

namespace flsim {
SeabedTexture::SeabedTexture(const SeabedSpec& spec) {
  const int n = kSize;
  const bool ripples = spec.ripple_wavelength_m > 0.0 && spec.ripple_slope > 0.0;
  if (spec.roughness <= 0.0 && !ripples) return;
  std::vector<float> slope(2 * size_t(n) * n, 0.0f);  // row-major pairs, coded into tiles at the end

  if (spec.roughness > 0.0) {
    // Spectral synthesis: a random-phase, isotropic von Karman spectrum
    // P(k) ~ (k^2 + k0^2)^(-beta/2), beta = 3.5, correlation length 2 pi / k0 = 8 m. The slope
    // field is the inverse DFT of i k H(k), so it tiles seamlessly and has no lattice artefacts.
    const double L = n * kCellM, k0 = 2.0 * kPi / 8.0, beta = 3.5;
    cv::Mat gx(n, n, CV_64FC2), gy(n, n, CV_64FC2);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int fi = i <= n / 2 ? i : i - n, fj = j <= n / 2 ? j : j - n;
        const double kx = 2.0 * kPi * fi / L, ky = 2.0 * kPi * fj / L;
        const double k2 = kx * kx + ky * ky;
        // Hermitian symmetry is not enforced; the real part of the inverse transform is used.
        const uint64_t h = hashKeys(spec.texture_seed, uint64_t(i), uint64_t(j));
        const double amp = (i == 0 && j == 0) ? 0.0 : std::pow(k2 + k0 * k0, -beta / 4.0);
        const double phase = 2.0 * kPi * uniformFromHash(h);
        const double re = amp * std::cos(phase), im = amp * std::sin(phase);
        // d/dx of H e^{i k.x} is i kx H.
        gx.at<cv::Vec2d>(j, i) = cv::Vec2d(-kx * im, kx * re);
        gy.at<cv::Vec2d>(j, i) = cv::Vec2d(-ky * im, ky * re);
      }
    cv::Mat sx, sy;
    cv::dft(gx, sx, cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT);
    cv::dft(gy, sy, cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT);
    double sum2 = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        sum2 += sx.at<double>(j, i) * sx.at<double>(j, i) + sy.at<double>(j, i) * sy.at<double>(j, i);
    const double scale = spec.roughness / std::sqrt(sum2 / double(n) / double(n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        slope[2 * (size_t(j) * n + i)] = static_cast<float>(sx.at<double>(j, i) * scale);
        slope[2 * (size_t(j) * n + i) + 1] = static_cast<float>(sy.at<double>(j, i) * scale);
      }
    noise_rms_ = spec.roughness;
  }

  if (ripples) {
    // h = A sin(kx x + ky y) with |k| A = ripple_slope; (kx, ky) rounded to whole waves per period.
    const double period = n * kCellM;
    const double waves = period / spec.ripple_wavelength_m;
    const double nx = std::round(waves * std::cos(spec.ripple_direction_rad));
    const double ny = std::round(waves * std::sin(spec.ripple_direction_rad));
    const double kx = 2.0 * kPi * nx / period, ky = 2.0 * kPi * ny / period;
    const double k = std::hypot(kx, ky);
    if (k > 0.0) {
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const double c = spec.ripple_slope * std::cos(kx * x * kCellM + ky * y * kCellM);
          slope[2 * (size_t(y) * n + x)] += static_cast<float>(c * kx / k);
          slope[2 * (size_t(y) * n + x) + 1] += static_cast<float>(c * ky / k);
        }
    }
  }

  float max_abs = 0.0f;
  for (const float v : slope) max_abs = std::max(max_abs, std::abs(v));
  if (!(max_abs > 0.0f)) return;
  step_ = max_abs / 127.0f;
  tiles_.assign(size_t(n / kTileX) * (n / kTileY) + 1, Tile{});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int c = 0; c < 2; ++c)
        tiles_[tileOf(unsigned(x), unsigned(y))].v[slotOf(unsigned(x), unsigned(y)) + unsigned(c)] =
            static_cast<Code>(std::lround(std::clamp(slope[2 * (size_t(y) * n + x) + c] / step_, -127.0f, 127.0f)));
}

void SeabedTexture::slopes(int n, const float* x, const float* y, const int32_t* on, float* sx, float* sy) const {
  int i = 0;
#if defined(__AVX512F__)
  if (!tiles_.empty()) {
    // slope() on 16 points at a time, in the same operations (so the same bits). A cell's two
    // codes are its first two bytes of a 32-bit gather (the spare tile keeps the last cell's
    // read inside the table); lanes that are off, or past n, are not read.
    using V = float __attribute__((vector_size(64)));
    using Vi = int32_t __attribute__((vector_size(64)));
    using Vu = uint32_t __attribute__((vector_size(64)));
    const auto floor = [](V f) {  // (the masked form: GCC 12 warns of the unmasked one's undefined source)
      return V(_mm512_maskz_roundscale_ps(__mmask16(0xffff), __m512(f), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC));
    };
    const auto* base = reinterpret_cast<const int*>(tiles_.data());
    // The low bits of int64(f) (what slope() takes) for any f an int64 holds: f - 1024
    // floor(f / 1024) is exact in float.
    const auto wrap = [&](V f) {
      const V q = floor(f * (1.0f / kSize));
      return Vu(__builtin_convertvector(f - q * float(kSize), Vi) & (kSize - 1));
    };
    const auto offset = [](Vu ix, Vu iy) {  // byte offset of cell (ix, iy)
      return tileOf(ix, iy) * unsigned(sizeof(Tile)) + slotOf(ix, iy);
    };
    const auto codes = [&](__mmask16 lanes, Vu off, V& cx, V& cy) {
      const Vi w = Vi(_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), lanes, __m512i(off), base, 1));
      cx = __builtin_convertvector((w << 24) >> 24, V);
      cy = __builtin_convertvector((w << 16) >> 24, V);
    };
    for (; i < n; i += 16) {
      const int m = std::min(16, n - i);
      const __mmask16 in = _cvtu32_mask16((1U << m) - 1U);
      const __mmask16 lanes =
          _mm512_mask_cmpneq_epi32_mask(in, _mm512_maskz_loadu_epi32(in, on + i), _mm512_setzero_si512());
      const V fx = V(_mm512_maskz_loadu_ps(lanes, x + i)) * kInvCell;
      const V fy = V(_mm512_maskz_loadu_ps(lanes, y + i)) * kInvCell;
      const V flx = floor(fx), fly = floor(fy);
      const V ax = fx - flx, ay = fy - fly;
      const Vu ix = wrap(flx), iy = wrap(fly);
      const Vu jx = (ix + 1) & (kSize - 1), jy = (iy + 1) & (kSize - 1);
      V ax0, ay0, bx, by, cx, cy, dx, dy;
      codes(lanes, offset(ix, iy), ax0, ay0);
      codes(lanes, offset(jx, iy), bx, by);
      codes(lanes, offset(ix, jy), cx, cy);
      codes(lanes, offset(jx, jy), dx, dy);
      const V rx = step_ * lerp2(ax0, bx, cx, dx, ax, ay);
      const V ry = step_ * lerp2(ay0, by, cy, dy, ax, ay);
      _mm512_mask_storeu_ps(sx + i, in, _mm512_maskz_mov_ps(lanes, __m512(rx)));
      _mm512_mask_storeu_ps(sy + i, in, _mm512_maskz_mov_ps(lanes, __m512(ry)));
    }
    return;
  }
#endif
  for (; i < n; ++i) {
    sx[i] = sy[i] = 0.0f;
    if (on[i]) slope(x[i], y[i], sx[i], sy[i]);
  }
}

}  // namespace flsim
