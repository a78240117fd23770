#pragma once
// Inlinable double-precision sin/cos and exp for the particle loops, and a log-sum-exp. libm's
// sin/cos/exp are calls GCC cannot vectorise without -ffast-math; these are polynomials plus bit
// tricks, so a loop over particles compiles to SIMD code, and they stay accurate to ~1e-15 (far
// below what any weight or pose needs, and what lets the fast SE(2) projection match projectObb
// to 1e-9).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace flsim {

/// sin and cos of `a` for |a| <= 8 rad (particle yaws are kept in [-pi, pi)); absolute error
/// < 1e-15. Cody-Waite reduction to |r| <= pi/4, Taylor polynomials to r^15 / r^16.
inline void sinCos(double a, double& s, double& c) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPio2Hi = 1.5707963267948966192;  // double nearest pi/2
  constexpr double kPio2Lo = 6.123233995736766e-17;  // pi/2 - kPio2Hi
  const double k = __builtin_floor(a * kTwoOverPi + 0.5);
  const double r = (a - k * kPio2Hi) - k * kPio2Lo;
  const double r2 = r * r;
  const double sr =
      r + r * r2 *
              (-1.0 / 6 +
               r2 * (1.0 / 120 +
                     r2 * (-1.0 / 5040 +
                           r2 * (1.0 / 362880 +
                                 r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800.0 + r2 * (-1.0 / 1307674368000.0)))))));
  const double cr =
      1.0 +
      r2 * (-0.5 + r2 * (1.0 / 24 +
                         r2 * (-1.0 / 720 + r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 +
                                                                      r2 * (1.0 / 479001600.0 +
                                                                            r2 * (-1.0 / 87178291200.0 +
                                                                                  r2 * (1.0 / 20922789888000.0))))))));
  // Quadrant q = k mod 4: (s, c) = (S, C), (C, -S), (-S, -C), (-C, S).
  const double q = k - 4.0 * __builtin_floor(k * 0.25);
  // (Bitwise | and &, not || and &&: short-circuit branches would stop vectorisation.)
  const bool odd = (q == 1.0) | (q == 3.0);
  const double s0 = odd ? cr : sr, c0 = odd ? sr : cr;
  s = (q >= 2.0) ? -s0 : s0;
  c = ((q == 1.0) | (q == 2.0)) ? -c0 : c0;
}

/// exp(x) for x <= 0, relative error < 1e-15; x below -708 gives exp(-708) ~ 3e-308 (a weight
/// that small is zero for every purpose, and it keeps the result a normal number). NaN is not
/// allowed.
inline double expNonPositive(double x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  x = x < -708.0 ? -708.0 : (x > 0.0 ? 0.0 : x);
  const double k = __builtin_floor(x * kLog2e + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;  // |r| <= ln2 / 2
  const double p =
      1.0 +
      r * (1.0 + r * (1.0 / 2 +
                      r * (1.0 / 6 +
                           r * (1.0 / 24 +
                                r * (1.0 / 120 +
                                     r * (1.0 / 720 +
                                          r * (1.0 / 5040 +
                                               r * (1.0 / 40320 +
                                                    r * (1.0 / 362880 +
                                                         r * (1.0 / 3628800 +
                                                              r * (1.0 / 39916800 + r * (1.0 / 479001600.0))))))))))));
  const uint64_t bits = uint64_t(int64_t(k) + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

/// log sum_i exp(l_i) over n values (n > 0), stable for values far below -745 (log weights of
/// particles 100 m off). Not for the per-update normalisation (normalizeLogWeights fuses it);
/// for the few extra log-sums sensor resetting takes.
inline double logSumExp(const double* l, size_t n) {
  double mx = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) mx = std::max(mx, l[i]);
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) sum += std::exp(l[i] - mx);
  return mx + std::log(sum);
}

}  // namespace flsim
