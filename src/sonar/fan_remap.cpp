#include "flsim/sonar/fan_remap.h"

#include <algorithm>
#include <cmath>

namespace flsim {

FanRemap::FanRemap(const ProjectionModel& model, const std::vector<double>& bearings, int bins, double bin_m)
    : width_(int(model.width)), height_(int(model.height)), bins_(bins) {
  const size_t n = size_t(width_) * height_;
  cell_.assign(n, -1);
  nearest_.assign(n, -1);
  wb_.assign(n, 0.0f);
  wk_.assign(n, 0.0f);
  db_.assign(n, 0);
  dk_.assign(n, 0);
  packed_.assign(n, 0);
  const int beams = int(bearings.size());
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const Spherical s = pixelToPolar(model, Vector2(u + 0.5, v + 0.5));
      if (!inFan(model, s.range, s.azimuth)) continue;
      const size_t p = size_t(v) * width_ + u;
      // Fractional beam index between the two bracketing beam centres (clamped at the edges).
      const auto it = std::upper_bound(bearings.begin(), bearings.end(), s.azimuth);
      int b0 = int(it - bearings.begin()) - 1;
      double fb = 0.0;
      if (b0 < 0) {
        b0 = 0;
      } else if (b0 >= beams - 1) {
        b0 = beams - 1;
      } else {
        fb = (s.azimuth - bearings[size_t(b0)]) / (bearings[size_t(b0) + 1] - bearings[size_t(b0)]);
      }
      // Bin k is centred on (k + 0.5) bin_m.
      const double fk_all = std::clamp(s.range / bin_m - 0.5, 0.0, double(bins - 1));
      const int k0 = std::min(int(fk_all), bins - 1);
      const double fk = fk_all - k0;
      cell_[p] = b0 * bins + k0;
      db_[p] = b0 + 1 < beams ? bins : 0;
      dk_[p] = k0 + 1 < bins ? 1 : 0;
      wb_[p] = float(fb);
      wk_[p] = float(fk);
      const int bn = std::min(beams - 1, b0 + (fb >= 0.5 ? 1 : 0));
      const int kn = std::min(bins - 1, std::max(0, int(std::floor(s.range / bin_m))));
      nearest_[p] = bn * bins + kn;
      packed_[p] = uint32_t(std::lround(fb * 255.0)) | uint32_t(std::lround(fk * 255.0)) << 8 |
                   uint32_t(db_[p] != 0) << 16 | uint32_t(dk_[p] != 0) << 17 | uint32_t(bn != b0) << 18 |
                   uint32_t(kn != k0) << 19;
    }

  // Splat lists, grouped by pixel (counting sort keeps the cell order within a pixel).
  std::vector<std::pair<int32_t, int32_t>> pairs;  // (pixel, cell)
  for (int b = 0; b < beams; ++b)
    for (int k = 0; k < bins; ++k) {
      const double range = (k + 0.5) * bin_m;
      if (!inFan(model, range, bearings[size_t(b)])) continue;
      const Vector2 uv = polarToPixel(model, range, bearings[size_t(b)]);
      const int u = int(std::floor(uv.x())), v = int(std::floor(uv.y()));
      if (u < 0 || v < 0 || u >= width_ || v >= height_ || cell_[size_t(v) * width_ + u] < 0) continue;
      pairs.emplace_back(v * width_ + u, b * bins + k);
    }
  splat_begin_.assign(n + 1, 0);
  for (const auto& pc : pairs) ++splat_begin_[size_t(pc.first) + 1];
  for (size_t p = 0; p < n; ++p) splat_begin_[p + 1] += splat_begin_[p];
  splat_cells_.resize(pairs.size());
  std::vector<int32_t> fill(splat_begin_.begin(), splat_begin_.end() - 1);
  for (const auto& pc : pairs) splat_cells_[size_t(fill[size_t(pc.first)]++)] = pc.second;

  spans_.assign(size_t(height_), {});
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_;) {
      if (cell_[size_t(v) * width_ + u] < 0) {
        ++u;
        continue;
      }
      const int begin = u;
      while (u < width_ && cell_[size_t(v) * width_ + u] >= 0) ++u;
      spans_[size_t(v)].emplace_back(begin, u);
    }
}

void FanRemap::gather(const uint8_t* __restrict pu8, const float* __restrict strength, const uint16_t* __restrict pid,
                      const float* __restrict prange, uint8_t* __restrict fu8, uint16_t* __restrict fid,
                      float* __restrict frange, int block) const {
  const int32_t bins = bins_;
  const int row_begin = block * kBlockRows, row_end = std::min(height_, row_begin + kBlockRows);
  const size_t first = size_t(row_begin) * width_, count = size_t(row_end - row_begin) * width_;
  std::fill(fu8 + first, fu8 + first + count, uint8_t(0));
  std::fill(fid + first, fid + first + count, uint16_t(0));
  std::fill(frange + first, frange + first + count, 0.0f);
  const int32_t* __restrict sb = splat_begin_.data();
  const int32_t* __restrict sc = splat_cells_.data();
  for (int v = row_begin; v < row_end; ++v) {
    const size_t row = size_t(v) * width_;
    for (const auto& [u0, u1] : spans_[size_t(v)]) {
      for (int u = u0; u < u1; ++u) {
        const size_t p = row + u;
        const int32_t c = cell_[p];
        const uint32_t q = packed_[p];
        const int32_t wb = int32_t(q & 0xffU), wk = int32_t((q >> 8) & 0xffU);
        const int32_t db = (q & (1U << 16)) ? bins : 0, dk = (q & (1U << 17)) ? 1 : 0;
        // Fixed-point bilinear: weights in 1/255, rounded.
        const int32_t top = int32_t(pu8[c]) * (255 - wk) + int32_t(pu8[c + dk]) * wk;
        const int32_t bot = int32_t(pu8[c + db]) * (255 - wk) + int32_t(pu8[c + db + dk]) * wk;
        fu8[p] = uint8_t((top * (255 - wb) + bot * wb + 32512) / 65025);
        // Ground truth: the strongest echoing cell centred in the pixel, else the nearest cell.
        int32_t best = c + ((q & (1U << 18)) ? bins : 0) + ((q & (1U << 19)) ? 1 : 0);
        float best_strength = -1.0f;
        for (int32_t i = sb[p]; i < sb[p + 1]; ++i) {
          const int32_t cell = sc[i];
          if (pid[cell] != 0 && strength[cell] > best_strength) best = cell, best_strength = strength[cell];
        }
        fid[p] = pid[best];
        frange[p] = prange[best];
      }
    }
  }
}

size_t FanRemap::coveredPixels() const {
  return size_t(std::count_if(cell_.begin(), cell_.end(), [](int32_t c) { return c >= 0; }));
}

}  // namespace flsim
