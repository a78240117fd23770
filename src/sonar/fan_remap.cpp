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

  splat_.assign(size_t(blocks()), {});
  for (int b = 0; b < beams; ++b)
    for (int k = 0; k < bins; ++k) {
      const double range = (k + 0.5) * bin_m;
      if (!inFan(model, range, bearings[size_t(b)])) continue;
      const Vector2 uv = polarToPixel(model, range, bearings[size_t(b)]);
      const int u = int(std::floor(uv.x())), v = int(std::floor(uv.y()));
      if (u < 0 || v < 0 || u >= width_ || v >= height_) continue;
      splat_[size_t(v / kBlockRows)].emplace_back(b * bins + k, v * width_ + u);
    }
}

void FanRemap::gather(const uint8_t* __restrict pu8, const float* __restrict strength, const uint16_t* __restrict pid,
                      const float* __restrict prange, uint8_t* __restrict fu8, uint16_t* __restrict fid,
                      float* __restrict frange, float* __restrict fstrength, int block) const {
  const int32_t bins = bins_;
  const int row_begin = block * kBlockRows, row_end = std::min(height_, row_begin + kBlockRows);
  for (int v = row_begin; v < row_end; ++v) {
    const size_t row = size_t(v) * width_;
    for (int u = 0; u < width_; ++u) {
      const size_t p = row + u;
      const int32_t c = cell_[p];
      if (c < 0) {
        fu8[p] = 0;
        fid[p] = 0;
        frange[p] = 0.0f;
        continue;
      }
      const uint32_t q = packed_[p];
      const int32_t wb = int32_t(q & 0xffU), wk = int32_t((q >> 8) & 0xffU);
      const int32_t db = (q & (1U << 16)) ? bins : 0, dk = (q & (1U << 17)) ? 1 : 0;
      // Fixed-point bilinear: weights in 1/255, rounded.
      const int32_t top = int32_t(pu8[c]) * (255 - wk) + int32_t(pu8[c + dk]) * wk;
      const int32_t bot = int32_t(pu8[c + db]) * (255 - wk) + int32_t(pu8[c + db + dk]) * wk;
      fu8[p] = uint8_t((top * (255 - wb) + bot * wb + 32512) / 65025);
      const int32_t n = c + ((q & (1U << 18)) ? bins : 0) + ((q & (1U << 19)) ? 1 : 0);
      fid[p] = pid[n];
      frange[p] = prange[n];
    }
  }
  // Splat: cells whose centre falls in a pixel replace its nearest-cell sample, the strongest
  // winning; cells are visited in a fixed order, so ties resolve the same way every time.
  for (int v = row_begin; v < row_end; ++v)
    std::fill(fstrength + size_t(v) * width_, fstrength + size_t(v + 1) * width_, -1.0f);
  for (const auto& [c, p] : splat_[size_t(block)]) {
    if (pid[c] == 0 || strength[c] <= fstrength[p]) continue;
    fstrength[p] = strength[c];
    fid[p] = pid[c];
    frange[p] = prange[c];
  }
}

size_t FanRemap::coveredPixels() const {
  return size_t(std::count_if(cell_.begin(), cell_.end(), [](int32_t c) { return c >= 0; }));
}

}  // namespace flsim
