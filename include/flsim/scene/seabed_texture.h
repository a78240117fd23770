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
    if (!slope_.empty()) {
      const float fx = x * kInvCell, fy = y * kInvCell;
      const float flx = std::floor(fx), fly = std::floor(fy);
      const float ax = fx - flx, ay = fy - fly;
      const int ix = static_cast<int>(static_cast<int64_t>(flx) & (kSize - 1));
      const int iy = static_cast<int>(static_cast<int64_t>(fly) & (kSize - 1));
      const int jx = (ix + 1) & (kSize - 1), jy = (iy + 1) & (kSize - 1);
      const size_t a = size_t(iy) * kSize + ix, b = size_t(iy) * kSize + jx;
      const size_t c = size_t(jy) * kSize + ix, d = size_t(jy) * kSize + jx;
      const float* t = slope_.data();
      sx = lerp2(t[2 * a], t[2 * b], t[2 * c], t[2 * d], ax, ay);
      sy = lerp2(t[2 * a + 1], t[2 * b + 1], t[2 * c + 1], t[2 * d + 1], ax, ay);
    }
  }

  /// RMS magnitude of the noise slope (ripples excluded); equals SeabedSpec::roughness.
  double rmsSlope() const { return noise_rms_; }

 private:
  static constexpr float kInvCell = static_cast<float>(1.0 / kCellM);
  static float lerp2(float a, float b, float c, float d, float ax, float ay) {
    const float top = a + (b - a) * ax, bot = c + (d - c) * ax;
    return top + (bot - top) * ay;
  }

  // kSize x kSize (dh/dx, dh/dy) pairs, row-major (y rows): a lookup's two slopes share lines.
  std::vector<float> slope_;
  double noise_rms_{0.0};
};

}  // namespace flsim
