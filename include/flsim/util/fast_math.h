#pragma once
// Small, inlinable math for per-bin and per-ray loops: a 32-bit integer hash (so counter-based
// noise vectorises) and a log2 accurate to ~5e-6, which is plenty for 8-bit display values and
// for exponential variates.
#include <cstdint>
#include <cstring>

namespace flsim {

/// "lowbias32" integer hash (C. Wellons): full avalanche, two multiplies.
inline uint32_t hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

/// log2(x) for finite x > 0, |error| < 1e-5; exact at powers of two.
inline float fastLog2(float x) {
  uint32_t i;
  std::memcpy(&i, &x, sizeof i);
  const float e = float(int32_t((i >> 23) & 0xffU) - 127);
  i = (i & 0x007fffffU) | 0x3f800000U;  // mantissa in [1, 2)
  float m;
  std::memcpy(&m, &i, sizeof m);
  // log2(1 + u), u in [0, 1): the degree-6 Chebyshev interpolant, its constant term dropped so
  // that log2(1) = 0 (|error| < 5e-6). Multiplies only: the atanh series this replaces needed a
  // division, the costliest step of a per-bin loop.
  const float u = m - 1.0f;
  return e + u * (1.4424535f +
                  u * (-0.717312753f + u * (0.454508483f + u * (-0.272697568f + u * (0.117613085f + u * -0.0245685354f)))));
}

/// Exponential(1) variate from 32 random bits: -ln(u), u in (0, 1).
inline float exponentialFromBits(uint32_t bits) {
  const float u = (float(bits >> 8) + 0.5f) * (1.0f / 16777216.0f);
  return -0.69314718f * fastLog2(u);
}

/// Key of item k in a stream: spreads consecutive k before hashing.
inline uint32_t streamBits(uint32_t stream_key, uint32_t k) {
  return hash32(stream_key ^ (k * 0x9e3779b9U));
}

}  // namespace flsim
