#pragma once
// Cache hints for the renderer's stages: ask for lines a later step will write, so the misses
// overlap other work. Hints only: results do not depend on them.
#include <cstdint>

namespace flsim {

/// Asks for the cache lines of [from, to) with the intent to write them.
inline void prefetchForWrite(const void* from, const void* to) {
  for (uintptr_t line = uintptr_t(from) & ~uintptr_t(63); line < uintptr_t(to); line += 64)
    __builtin_prefetch(reinterpret_cast<const void*>(line), 1, 3);
}

}  // namespace flsim
