#include "flsim/util/npy.h"

#include <cstring>

#include "flsim/util/staged_output.h"

namespace flsim {
namespace {

template <typename T>
const char* descr();
template <>
const char* descr<float>() {
  return "<f4";
}
template <>
const char* descr<double>() {
  return "<f8";
}
template <>
const char* descr<uint16_t>() {
  return "<u2";
}
template <>
const char* descr<uint8_t>() {
  return "|u1";
}
template <>
const char* descr<int32_t>() {
  return "<i4";
}

}  // namespace

template <typename T>
std::string npyBytes(const T* data, size_t rows, size_t cols) {
  std::string header = std::string("{'descr': '") + descr<T>() + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' is padded to a multiple of 64.
  const size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  out += header;
  const size_t n = rows * cols * sizeof(T);
  const size_t offset = out.size();
  out.resize(offset + n);
  std::memcpy(&out[offset], data, n);
  return out;
}

template <typename T>
void writeNpy(const std::filesystem::path& path, const T* data, size_t rows, size_t cols) {
  writeFileAtomic(path, npyBytes(data, rows, cols));
}

#define FLSIM_NPY(T)                                          \
  template std::string npyBytes<T>(const T*, size_t, size_t); \
  template void writeNpy<T>(const std::filesystem::path&, const T*, size_t, size_t);
FLSIM_NPY(float)
FLSIM_NPY(double)
FLSIM_NPY(uint16_t)
FLSIM_NPY(uint8_t)
FLSIM_NPY(int32_t)
#undef FLSIM_NPY

}  // namespace flsim
