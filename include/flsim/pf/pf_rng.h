#pragma once
// The particle filter's randomness: a counter-based stream owned by the caller (state, not
// model). Scalar draws hash (seed, counter); a batch of per-particle draws takes one 32-bit
// key from the stream and hashes (key, particle, channel), so a loop over particles needs no
// sequential generator state, vectorises, and gives the same numbers in any order.
#include <cmath>
#include <cstdint>

#include "flsim/util/fast_math.h"
#include "flsim/util/hash.h"

namespace flsim {

/// A seeded, counter-based random stream (SplitMix64 of seed and counter). Copyable; two
/// copies produce the same numbers.
class PfRng {
 public:
  explicit PfRng(uint64_t seed = 1) : seed_(seed) {}

  /// 64 random bits; advances the stream.
  uint64_t next() { return hashKeys(seed_, counter_++); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  /// Standard normal (Box-Muller in double; for scalar draws outside hot loops).
  double normal() {
    const double u1 = (double(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  /// The key of one batch of per-particle draws (see batchBits); advances the stream.
  uint32_t batchKey() { return uint32_t(next() >> 32); }

  uint64_t seed() const { return seed_; }
  uint64_t counter() const { return counter_; }

 private:
  uint64_t seed_;
  uint64_t counter_{0};
};

/// 32 random bits for draw `channel` (0..7) of particle `i` in the batch `key`.
inline uint32_t batchBits(uint32_t key, uint32_t i, uint32_t channel) {
  return streamBits(key, i * 8u + channel);
}

/// Uniform in (0, 1) from the top 24 bits.
inline float uniformFromBits(uint32_t bits) {
  return (float(bits >> 8) + 0.5f) * (1.0f / 16777216.0f);
}

/// Two independent standard normal variates from 64 random bits, branch-free (it vectorises):
/// Box-Muller with radius sqrt(-2 ln u1) (fastLog2, |error| < 1e-5 in log2 u1, so the radius
/// is exact to ~1e-5 relative) and the angle drawn as a quarter-turn phi = (pi/2) u2 plus two
/// independent sign bits, which makes the angle uniform on the full circle. The radius is
/// bounded by sqrt(2 ln 2^25) = 5.9, i.e. the tails are cut at 5.9 sigma.
inline void normalPairFromBits(uint32_t b0, uint32_t b1, float& n0, float& n1) {
  const float u1 = uniformFromBits(b0);
  const float r = std::sqrt(-1.3862944f * fastLog2(u1));  // -2 ln u1 = -2 ln2 log2 u1
  // psi = phi - pi/4 in (-pi/4, pi/4): Taylor to psi^7 / psi^8 (error < 4e-7).
  const float psi = uniformFromBits(b1) * 1.5707964f - 0.78539819f, p2 = psi * psi;
  const float sp = psi * (1.0f + p2 * (-1.0f / 6 + p2 * (1.0f / 120 + p2 * (-1.0f / 5040))));
  const float cp = 1.0f + p2 * (-0.5f + p2 * (1.0f / 24 + p2 * (-1.0f / 720 + p2 * (1.0f / 40320))));
  const float k = 0.70710678f * r;  // cos phi = (cp - sp) / sqrt2, sin phi = (cp + sp) / sqrt2
  const float c = k * (cp - sp), s = k * (cp + sp);
  n0 = (b1 & 1u) ? -c : c;
  n1 = (b1 & 2u) ? -s : s;
}

}  // namespace flsim
