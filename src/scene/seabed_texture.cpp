#include "flsim/scene/seabed_texture.h"

#include "flsim/util/hash.h"

namespace flsim {
namespace {

// Periodic value noise of `period` lattice cells over the kSize texture, smoothstep-blended.
void addOctave(std::vector<double>& h, int period, double amplitude, uint64_t seed) {
  const int n = SeabedTexture::kSize;
  std::vector<double> lattice(size_t(period) * period);
  for (int j = 0; j < period; ++j)
    for (int i = 0; i < period; ++i)
      lattice[size_t(j) * period + i] = 2.0 * uniformFromHash(hashKeys(seed, uint64_t(i), uint64_t(j))) - 1.0;
  const double cells_per_node = double(n) / period;
  for (int y = 0; y < n; ++y) {
    const double fy = y / cells_per_node;
    const int y0 = int(fy) % period, y1 = (y0 + 1) % period;
    double ty = fy - std::floor(fy);
    ty = ty * ty * (3.0 - 2.0 * ty);
    for (int x = 0; x < n; ++x) {
      const double fx = x / cells_per_node;
      const int x0 = int(fx) % period, x1 = (x0 + 1) % period;
      double tx = fx - std::floor(fx);
      tx = tx * tx * (3.0 - 2.0 * tx);
      const double a = lattice[size_t(y0) * period + x0], b = lattice[size_t(y0) * period + x1];
      const double c = lattice[size_t(y1) * period + x0], d = lattice[size_t(y1) * period + x1];
      const double top = a + (b - a) * tx, bot = c + (d - c) * tx;
      h[size_t(y) * n + x] += amplitude * (top + (bot - top) * ty);
    }
  }
}

}  // namespace

SeabedTexture::SeabedTexture(const SeabedSpec& spec) {
  const int n = kSize;
  const bool ripples = spec.ripple_wavelength_m > 0.0 && spec.ripple_slope > 0.0;
  if (spec.roughness <= 0.0 && !ripples) return;
  sx_.assign(size_t(n) * n, 0.0f);
  sy_.assign(size_t(n) * n, 0.0f);

  if (spec.roughness > 0.0) {
    // Fractal relief: features from ~25 m patches down to ~0.2 m grains, amplitude ~ size^0.8,
    // so large patches dominate the height but small grains still tilt the normal.
    std::vector<double> h(size_t(n) * n, 0.0);
    int octave = 0;
    for (int period = 2; period <= 256; period *= 2, ++octave)
      addOctave(h, period, std::pow(double(n) / period, 0.8), hashKeys(spec.texture_seed, uint64_t(octave)));
    std::vector<double> gx(h.size()), gy(h.size());
    double sum2 = 0.0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const size_t i = size_t(y) * n + x;
        gx[i] = 0.5 * (h[size_t(y) * n + ((x + 1) % n)] - h[size_t(y) * n + ((x + n - 1) % n)]);
        gy[i] = 0.5 * (h[size_t((y + 1) % n) * n + x] - h[size_t((y + n - 1) % n) * n + x]);
        sum2 += gx[i] * gx[i] + gy[i] * gy[i];
      }
    const double scale = spec.roughness / std::sqrt(sum2 / double(h.size()));
    for (size_t i = 0; i < h.size(); ++i) {
      sx_[i] = static_cast<float>(gx[i] * scale);
      sy_[i] = static_cast<float>(gy[i] * scale);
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
          sx_[size_t(y) * n + x] += static_cast<float>(c * kx / k);
          sy_[size_t(y) * n + x] += static_cast<float>(c * ky / k);
        }
    }
  }
}


}  // namespace flsim
