// npyBytes: NumPy format 1.0, little endian, 64-byte aligned header.
#include "flsim/util/npy.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace flsim {
namespace {

size_t headerLength(const std::string& b) {
  return size_t(static_cast<unsigned char>(b[8])) | (size_t(static_cast<unsigned char>(b[9])) << 8);
}

TEST(Npy, FloatLayout) {
  const float data[6] = {1.0f, 2.5f, -3.0f, 4.0f, 1e-3f, 6.0f};
  const std::string b = npyBytes(data, 2, 3);
  ASSERT_GE(b.size(), 10u);
  EXPECT_EQ(b.substr(0, 6), std::string("\x93NUMPY", 6));
  EXPECT_EQ(b[6], '\x01');  // version 1.0
  EXPECT_EQ(b[7], '\x00');
  const size_t hlen = headerLength(b);
  EXPECT_EQ((10 + hlen) % 64, 0u);
  ASSERT_GE(b.size(), 10 + hlen);
  const std::string header = b.substr(10, hlen);
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos) << header;
  EXPECT_NE(header.find("'fortran_order': False"), std::string::npos) << header;
  EXPECT_NE(header.find("'shape': (2, 3)"), std::string::npos) << header;
  EXPECT_EQ(header.back(), '\n');
  EXPECT_EQ(header.front(), '{');
  // Data follows the header exactly, with nothing after it.
  ASSERT_EQ(b.size(), 10 + hlen + sizeof data);
  EXPECT_EQ(std::memcmp(b.data() + 10 + hlen, data, sizeof data), 0);
}

TEST(Npy, OtherTypesAndShapes) {
  const uint16_t u16[4] = {1, 2, 65535, 0};
  const std::string b = npyBytes(u16, 4, 1);
  const size_t hlen = headerLength(b);
  EXPECT_EQ((10 + hlen) % 64, 0u);
  EXPECT_NE(b.find("'descr': '<u2'"), std::string::npos);
  EXPECT_NE(b.find("'shape': (4, 1)"), std::string::npos);
  ASSERT_EQ(b.size(), 10 + hlen + sizeof u16);
  EXPECT_EQ(std::memcmp(b.data() + 10 + hlen, u16, sizeof u16), 0);

  std::vector<double> big(512 * 440, 0.5);
  const std::string d = npyBytes(big.data(), 512, 440);
  const size_t dlen = headerLength(d);
  EXPECT_EQ((10 + dlen) % 64, 0u);
  EXPECT_NE(d.find("'descr': '<f8'"), std::string::npos);
  EXPECT_NE(d.find("'shape': (512, 440)"), std::string::npos);
  EXPECT_EQ(d.size(), 10 + dlen + big.size() * sizeof(double));
}

}  // namespace
}  // namespace flsim
