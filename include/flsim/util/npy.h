#pragma once
// NumPy .npy writer (format 1.0, little endian, C order): the lossless format for float polar
// data and ground-truth maps; `numpy.load` reads it as is.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace flsim {

/// The bytes of an .npy file holding `rows` x `cols` values of type T (float, uint16_t,
/// uint8_t, int32_t or double).
template <typename T>
std::string npyBytes(const T* data, size_t rows, size_t cols);

/// Writes an .npy file atomically; throws Error naming the path on failure.
template <typename T>
void writeNpy(const std::filesystem::path& path, const T* data, size_t rows, size_t cols);

}  // namespace flsim
