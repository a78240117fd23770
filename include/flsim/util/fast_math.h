#pragma once
// Small, inlinable math for per-bin and per-ray loops: a 32-bit integer hash (so counter-based
// noise vectorises) and a log2 accurate to ~1e-4, which is plenty for 8-bit display values and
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

/// log2(x) for finite x > 0, |error| < 1e-4.
inline float fastLog2(float x) {
  uint32_t i;
  std::memcpy(&i, &x, sizeof i);
  const float e = float(int32_t((i >> 23) & 0xffU) - 127);
  i = (i & 0x007fffffU) | 0x3f800000U;  // mantissa in [1, 2)
  float m;
  std::memcpy(&m, &i, sizeof m);
  // log2(m) = (2 / ln 2) atanh(t), t = (m - 1) / (m + 1) in [0, 1/3): odd series to t^7
  // (truncation < 2e-5).
  const float t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
  return e + 2.8853901f * t * (1.0f + t2 * (0.33333333f + t2 * (0.2f + t2 * 0.14285714f)));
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
