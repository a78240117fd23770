#pragma once
// Counter-based randomness. Every random number flsim draws inside a frame is a pure function
// of (seed, key...), so results do not depend on the thread count or the order of work.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace flsim {

/// SplitMix64 finaliser: a bijective 64-bit mixer with good avalanche.
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// Hash of an ordered list of keys.
constexpr uint64_t hashKeys(uint64_t a, uint64_t b) {
  return mix64(a ^ mix64(b));
}
constexpr uint64_t hashKeys(uint64_t a, uint64_t b, uint64_t c) {
  return hashKeys(hashKeys(a, b), c);
}
constexpr uint64_t hashKeys(uint64_t a, uint64_t b, uint64_t c, uint64_t d) {
  return hashKeys(hashKeys(a, b, c), d);
}

/// Uniform in the open interval (0, 1) from the top 24 bits of a hash.
inline float uniformFromHash(uint64_t h) {
  return (static_cast<float>(h >> 40) + 0.5f) * (1.0f / 16777216.0f);
}

/// Exponential(1) variate (intensity of fully developed speckle).
inline float exponentialFromHash(uint64_t h) {
  return -std::log(uniformFromHash(h));
}

/// Standard normal variate (Box-Muller on two independent halves of one hash chain).
inline float normalFromHash(uint64_t h) {
  const float u1 = uniformFromHash(h);
  const float u2 = uniformFromHash(mix64(h));
  return std::sqrt(-2.0f * std::log(u1)) * std::cos(6.2831853f * u2);
}

/// 64-bit FNV-1a of `n` bytes, continuing from `h` (stable across platforms and runs): names and
/// file contents to keys, and digests of arrays.
constexpr uint64_t kFnv1aBasis = 0xcbf29ce484222325ULL;
inline uint64_t fnv1a64(const void* data, size_t n, uint64_t h = kFnv1aBasis) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ bytes[i]) * 0x100000001b3ULL;
  return h;
}
inline uint64_t fnv1a64(const std::string& text) {
  return fnv1a64(text.data(), text.size());
}

/// A 64-bit hash as 16 lowercase hex digits.
inline std::string hex64(uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace flsim
