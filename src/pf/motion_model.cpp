#include "flsim/pf/motion_model.h"

#include <cmath>

#include "flsim/pf/pf_math.h"

namespace flsim {

IncrementStd incrementStd(const MotionNoise& n, const Pose2& u) {
  const double t2 = u.x * u.x + u.y * u.y, r2 = u.yaw * u.yaw;
  const double ft = n.min_translation_std_m, fr = n.min_rotation_std_rad;
  return {std::sqrt(n.alpha3 * t2 + n.alpha4 * r2 + ft * ft), std::sqrt(n.alpha1 * r2 + n.alpha2 * t2 + fr * fr)};
}

void predict(const MotionNoise& noise, const Pose2& u, ParticleSet& p, PfRng& rng) {
  const IncrementStd sd = incrementStd(noise, u);
  const double st = sd.translation_m, sr = sd.rotation_rad;
  const double ux = u.x, uy = u.y, uyaw = u.yaw;  // locals: no aliasing with the stores below
  const uint32_t key = rng.batchKey();
  const size_t n = p.size();
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict yaw = p.yaw.data();
  constexpr double kTwoPi = 6.283185307179586477, kInvTwoPi = 0.15915494309189533577;
  for (size_t i = 0; i < n; ++i) {
    float n0, n1, n2, n3;
    normalPairFromBits(batchBits(key, uint32_t(i), 0), batchBits(key, uint32_t(i), 1), n0, n1);
    normalPairFromBits(batchBits(key, uint32_t(i), 2), batchBits(key, uint32_t(i), 3), n2, n3);
    (void)n3;
    const double dx = ux + st * double(n0), dy = uy + st * double(n1), dyaw = uyaw + sr * double(n2);
    double s, c;
    sinCos(yaw[i], s, c);
    x[i] += c * dx - s * dy;
    y[i] += s * dx + c * dy;
    const double a = yaw[i] + dyaw;
    yaw[i] = a - kTwoPi * std::floor((a + 3.14159265358979323846) * kInvTwoPi);
  }
}

}  // namespace flsim
