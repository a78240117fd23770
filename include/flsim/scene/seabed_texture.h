#pragma once
// Procedural seabed micro-relief, stored as a periodic table of surface slopes so the renderer
// perturbs the seabed normal with one bilinear lookup per hit. The relief is a random-phase
// von Karman spectrum (isotropic, periodic) plus optional sand ripples, whose wave vector is rounded to a whole number
// of waves per period so the table tiles seamlessly; only the gradient is kept.
#include <cmath>
#include <cstdint>
#include <vector>

#include "flsim/scene/scene_description.h"

namespace flsim {

class SeabedTexture {
 public:
  static constexpr int kSize = 1024;      // cells per side (periodic)
  static constexpr double kCellM = 0.05;  // [m] cell size; period 51.2 m

  SeabedTexture() = default;
  explicit SeabedTexture(const SeabedSpec& spec);

  /// Slope (dh/dx, dh/dy) of the micro-relief at map position (x, y); bilinear, thread-safe.
  void slope(float x, float y, float& sx, float& sy) const {
    sx = sy = 0.0f;
    if (!tiles_.empty()) {
      const float fx = x * kInvCell, fy = y * kInvCell;
      const float flx = std::floor(fx), fly = std::floor(fy);
      const float ax = fx - flx, ay = fy - fly;
      const unsigned ix = static_cast<unsigned>(static_cast<int64_t>(flx) & (kSize - 1));
      const unsigned iy = static_cast<unsigned>(static_cast<int64_t>(fly) & (kSize - 1));
      const unsigned jx = (ix + 1) & (kSize - 1), jy = (iy + 1) & (kSize - 1);
      const Code* a = at(ix, iy);
      const Code* b = at(jx, iy);
      const Code* c = at(ix, jy);
      const Code* d = at(jx, jy);
      sx = step_ * lerp2<float>(a[0], b[0], c[0], d[0], ax, ay);
      sy = step_ * lerp2<float>(a[1], b[1], c[1], d[1], ax, ay);
    }
  }

  /// slope() at n points at once: (sx[i], sy[i]) = slope(x[i], y[i]) where on[i] != 0, else 0,
  /// bit for bit. The lookups are independent, so they run on vectors (with AVX-512).
  void slopes(int n, const float* x, const float* y, const int32_t* on, float* sx, float* sy) const;

  /// The table's quantisation step of a slope component (a value is off by at most half of it).
  float quantisationStep() const { return step_; }

  /// RMS magnitude of the noise slope (ripples excluded); equals SeabedSpec::roughness.
  double rmsSlope() const { return noise_rms_; }

 private:
  static constexpr float kInvCell = static_cast<float>(1.0 / kCellM);
  // On floats, or on vectors of them (slopes()): the same operations, so the same bits.
  template <typename F>
  static F lerp2(F a, F b, F c, F d, F ax, F ay) {
    const F top = a + (b - a) * ax, bot = c + (d - c) * ax;
    return top + (bot - top) * ay;
  }

  // The (dh/dx, dh/dy) pairs as 8-bit codes (slope = step_ x code), in tiles of 8 x 4 cells that
  // are one cache line each, tiles row-major. A lookup's four cells share a line 21 times in 32,
  // and the hits of neighbouring beams share tiles, so the part of the table a frame touches
  // stays in L2. (Row-major float pairs: 8 MB, two lines a lookup; the lookups took a tenth of
  // the frame's time, waiting on memory.) A code is off by at most half a step, 1/254 of the
  // slopes' range.
  using Code = int8_t;
  static constexpr int kTileX = 8, kTileY = 4;
  struct alignas(64) Tile {
    Code v[2 * kTileX * kTileY];
  };
  // (x, y) in [0, kSize): unsigned (or vectors of unsigned, in slopes()), so the divisions are
  // shifts.
  template <typename U>
  static U tileOf(U x, U y) {
    return y / kTileY * (kSize / kTileX) + x / kTileX;
  }
  template <typename U>
  static U slotOf(U x, U y) {
    return 2 * (y % kTileY * kTileX + x % kTileX);
  }
  const Code* at(unsigned x, unsigned y) const { return &tiles_[tileOf(x, y)].v[slotOf(x, y)]; }
  std::vector<Tile> tiles_;  // plus one spare tile at the end: a vector lookup reads 4 bytes a cell
  float step_{0.0f};
  double noise_rms_{0.0};
};

}  // namespace flsim
