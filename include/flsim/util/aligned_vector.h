#pragma once
// std::vector whose storage starts on a cache line. The renderer walks its [beam][bin] rows in
// 64-byte vectors; from malloc's 16-byte alignment every one of those loads and stores straddled
// two cache lines.
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace flsim {

template <typename T, size_t Align = 64>
struct AlignedAllocator {
  static_assert(Align >= alignof(T) && (Align & (Align - 1)) == 0, "alignment: a power of two, at least T's");
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };
  AlignedAllocator() noexcept = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) noexcept {}  // NOLINT: converting, as std::allocator's
  T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align))); }
  void deallocate(T* p, size_t) noexcept { ::operator delete(p, std::align_val_t(Align)); }
  template <typename U>
  bool operator==(const AlignedAllocator<U, Align>&) const noexcept {
    return true;
  }
  template <typename U>
  bool operator!=(const AlignedAllocator<U, Align>&) const noexcept {
    return false;
  }
};

/// A std::vector<T> aligned to a 64-byte cache line.
template <typename T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace flsim
