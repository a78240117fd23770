// AlignedVector: storage on a 64-byte line however it is made (sized, grown, copied, moved), and
// otherwise a std::vector.
#include "flsim/util/aligned_vector.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

namespace flsim {
namespace {

template <typename T>
bool onALine(const T* p) {
  return reinterpret_cast<uintptr_t>(p) % 64 == 0;
}

TEST(AlignedVector, StorageStartsOnACacheLineHoweverItIsMade) {
  int misaligned = 0;
  for (size_t n = 1; n < 5000; n = n * 3 + 1) {
    AlignedVector<uint8_t> bytes(n, 7);
    AlignedVector<float> floats;
    for (size_t i = 0; i < n; ++i) floats.push_back(float(i));  // regrown many times
    const AlignedVector<float> copy = floats;
    AlignedVector<float> moved = AlignedVector<float>(n, 1.0f);
    misaligned += !onALine(bytes.data()) + !onALine(floats.data()) + !onALine(copy.data()) + !onALine(moved.data());
    EXPECT_EQ(std::accumulate(copy.begin(), copy.end(), 0.0), double(n) * double(n - 1) / 2) << n;
  }
  EXPECT_EQ(misaligned, 0);
}

}  // namespace
}  // namespace flsim
