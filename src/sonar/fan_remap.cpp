#include "flsim/sonar/fan_remap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "flsim/util/error.h"

namespace flsim {

FanRemap::FanRemap(const ProjectionModel& model, const std::vector<double>& bearings, int bins, double bin_m,
                   const std::vector<int>& sector_begin)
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

  // Sector of every pixel: that of the beam bracketing its azimuth (clamped to the fan's
  // edges outside it). Along a row the azimuth falls monotonically with u, so each sector's
  // pixels in a row are one interval.
  const int sectors = int(sector_begin.size()) - 1;
  if (sectors < 1 || sector_begin.front() != 0 || sector_begin.back() != beams)
    throw Error("fan remap: sectors must cover the beams");
  std::vector<int> sector_of_beam(size_t(beams), 0);
  for (int s = 0; s < sectors; ++s)
    for (int b = sector_begin[size_t(s)]; b < sector_begin[size_t(s) + 1]; ++b) sector_of_beam[size_t(b)] = s;
  std::vector<int> pixel_sector(n, 0);
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) {
      const size_t p = size_t(v) * width_ + u;
      int b = cell_[p] >= 0 ? cell_[p] / bins : -1;
      if (b < 0) {
        const double theta = pixelToPolar(model, Vector2(u + 0.5, v + 0.5)).azimuth;
        b = int(std::upper_bound(bearings.begin(), bearings.end(), theta) - bearings.begin()) - 1;
        b = std::clamp(b, 0, beams - 1);
      }
      pixel_sector[p] = sector_of_beam[size_t(b)];
    }
  run_begin_.assign(size_t(sectors) + 1, 0);
  std::vector<std::vector<Run>> runs{size_t(sectors)};
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_;) {
      const size_t p = size_t(v) * width_ + u;
      const int s = pixel_sector[p];
      const bool inside = cell_[p] >= 0;
      int e = u + 1;
      while (e < width_ && pixel_sector[p + size_t(e - u)] == s && (cell_[p + size_t(e - u)] >= 0) == inside) ++e;
      runs[size_t(s)].push_back({int32_t(p), int32_t(p + size_t(e - u)), inside ? 0 : -1});
      u = e;
    }
  for (int s = 0; s < sectors; ++s) {
    run_begin_[size_t(s) + 1] = run_begin_[size_t(s)] + int32_t(runs[size_t(s)].size());
    runs_.insert(runs_.end(), runs[size_t(s)].begin(), runs[size_t(s)].end());
  }

  std::vector<int16_t> slots(n * kSlots, 0);  // [pixel][kSlots]
  std::vector<std::vector<int32_t>> overflow{size_t(sectors)};
  for (size_t p = 0; p < n; ++p) {
    if (cell_[p] < 0) continue;
    const int32_t begin = splat_begin_[p], count = splat_begin_[p + 1] - begin;
    int32_t cell = nearest_[p];
    for (int j = 0; j < kSlots; ++j) {
      if (j < count) cell = splat_cells_[size_t(begin + j)];
      const int32_t offset = cell - cell_[p];
      if (offset < INT16_MIN || offset > INT16_MAX) throw Error("fan remap: a pixel spans too many beams");
      slots[p * kSlots + size_t(j)] = int16_t(offset);
    }
    if (count > kSlots) overflow[size_t(pixel_sector[p])].push_back(int32_t(p));
  }
  for (Run& run : runs_) {
    if (run.table < 0) continue;
    run.table = int32_t(gather_cell_.size());
    for (int32_t p = run.begin; p < run.end; ++p) {
      gather_cell_.push_back(cell_[size_t(p)]);
      gather_packed_.push_back(packed_[size_t(p)]);
      for (int j = 0; j < kSlots; ++j) gather_slots_.push_back(slots[size_t(p) * kSlots + size_t(j)]);
    }
  }
  overflow_begin_.assign(size_t(sectors) + 1, 0);
  for (int s = 0; s < sectors; ++s) {
    overflow_begin_[size_t(s) + 1] = overflow_begin_[size_t(s)] + int32_t(overflow[size_t(s)].size());
    overflow_.insert(overflow_.end(), overflow[size_t(s)].begin(), overflow[size_t(s)].end());
  }
}

void FanRemap::gather(const uint8_t* __restrict pu8, const float* __restrict strength, const uint16_t* __restrict pid,
                      const float* __restrict prange, uint8_t* __restrict fu8, uint16_t* __restrict fid,
                      float* __restrict frange, int sector) const {
  const int32_t bins = bins_;
  for (int32_t i = run_begin_[size_t(sector)]; i < run_begin_[size_t(sector) + 1]; ++i) {
    const Run& run = runs_[size_t(i)];
    if (run.table < 0) {
      std::fill(fu8 + run.begin, fu8 + run.end, uint8_t(0));
      std::fill(fid + run.begin, fid + run.end, uint16_t(0));
      std::fill(frange + run.begin, frange + run.end, 0.0f);
      continue;
    }
    const int32_t* __restrict cells = gather_cell_.data() + run.table;
    const uint32_t* __restrict packed = gather_packed_.data() + run.table;
    const int16_t* __restrict slots = gather_slots_.data() + size_t(run.table) * kSlots;
    for (int32_t p = run.begin, t = 0; p < run.end; ++p, ++t) {
      const int32_t c = cells[t];
      const uint32_t q = packed[t];
      const int32_t wb = int32_t(q & 0xffU), wk = int32_t((q >> 8) & 0xffU);
      const int32_t db = (q & (1U << 16)) ? bins : 0, dk = (q & (1U << 17)) ? 1 : 0;
      // Fixed-point bilinear: weights in 1/255, rounded.
      const int32_t top = int32_t(pu8[c]) * (255 - wk) + int32_t(pu8[c + dk]) * wk;
      const int32_t bot = int32_t(pu8[c + db]) * (255 - wk) + int32_t(pu8[c + db + dk]) * wk;
      fu8[p] = uint8_t((top * (255 - wb) + bot * wb + 32512) / 65025);
      // Ground truth: the strongest echoing cell centred in the pixel, else the nearest cell.
      // Selects, not branches: which cell wins is unpredictable.
      int32_t best = c + ((q & (1U << 18)) ? bins : 0) + ((q & (1U << 19)) ? 1 : 0);
      float best_strength = -1.0f;
      for (int j = 0; j < kSlots; ++j) {
        const int32_t cell = c + slots[t * kSlots + j];
        const float s = pid[cell] != 0 ? strength[cell] : -1.0f;
        const bool take = s > best_strength;
        best_strength = take ? s : best_strength;
        best = take ? cell : best;
      }
      fid[p] = pid[best];
      frange[p] = prange[best];
    }
  }
  // Pixels with more cells than slots (near the apex, where a pixel spans many beams).
  const int32_t* __restrict sb = splat_begin_.data();
  const int32_t* __restrict sc = splat_cells_.data();
  for (int32_t i = overflow_begin_[size_t(sector)]; i < overflow_begin_[size_t(sector) + 1]; ++i) {
    const size_t p = size_t(overflow_[size_t(i)]);
    const uint32_t q = packed_[p];
    int32_t best = cell_[p] + ((q & (1U << 18)) ? bins : 0) + ((q & (1U << 19)) ? 1 : 0);
    float best_strength = -1.0f;
    for (int32_t j = sb[p]; j < sb[p + 1]; ++j) {
      const int32_t cell = sc[j];
      if (pid[cell] != 0 && strength[cell] > best_strength) best = cell, best_strength = strength[cell];
    }
    fid[p] = pid[best];
    frange[p] = prange[best];
  }
}

size_t FanRemap::coveredPixels() const {
  return size_t(std::count_if(cell_.begin(), cell_.end(), [](int32_t c) { return c >= 0; }));
}

}  // namespace flsim
