// The seabed micro-relief table: the statistics the scene asks for, seamless tiling, a
// continuous bilinear field, and ripples along their direction; the 8-bit codes add an error
// of at most half a step.
#include "flsim/scene/seabed_texture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace flsim {
namespace {

constexpr double kPeriod = SeabedTexture::kSize * SeabedTexture::kCellM;

SeabedSpec relief(double roughness) {
  SeabedSpec spec;
  spec.roughness = roughness;
  spec.ripple_wavelength_m = 0.0;
  return spec;
}

// RMS of the slope vector over one period, at the cell corners (a hair inside, for the floor).
double rmsSlope(const SeabedTexture& t) {
  double sum2 = 0.0;
  const int n = SeabedTexture::kSize;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      float sx, sy;
      t.slope(float((i + 1e-3) * SeabedTexture::kCellM), float((j + 1e-3) * SeabedTexture::kCellM), sx, sy);
      sum2 += double(sx) * sx + double(sy) * sy;
    }
  return std::sqrt(sum2 / (double(n) * n));
}

TEST(SeabedTexture, RmsSlopeIsTheRoughness) {
  for (const double roughness : {0.05, 0.12, 0.3}) {
    const SeabedTexture t(relief(roughness));
    EXPECT_EQ(t.rmsSlope(), roughness);
    EXPECT_NEAR(rmsSlope(t), roughness, 0.01 * roughness) << roughness;
    // The codes' step is a small part of the relief: well below the slope's RMS.
    EXPECT_GT(t.quantisationStep(), 0.0f);
    EXPECT_LT(t.quantisationStep(), 0.1 * roughness);
  }
}

TEST(SeabedTexture, FlatWithoutRoughnessOrRipples) {
  const SeabedTexture t(relief(0.0));
  float sx = 1.0f, sy = 1.0f;
  t.slope(3.2f, -7.9f, sx, sy);
  EXPECT_EQ(sx, 0.0f);
  EXPECT_EQ(sy, 0.0f);
}

TEST(SeabedTexture, TilesSeamlesslyAndIsContinuous) {
  const SeabedTexture t(relief(0.12));
  double worst_jump = 0.0, mean_change = 0.0;
  int samples = 0;
  for (int i = 0; i < 2000; ++i) {
    const float x = -40.0f + 0.0437f * float(i), y = 13.0f - 0.0291f * float(i);
    float sx, sy, px, py, qx, qy;
    t.slope(x, y, sx, sy);
    t.slope(x + float(kPeriod), y - float(2 * kPeriod), px, py);  // a whole number of periods away
    EXPECT_NEAR(px, sx, 1e-4f) << x << "," << y;
    EXPECT_NEAR(py, sy, 1e-4f) << x << "," << y;
    // A millimetre away the bilinear field has moved by a fraction of a code step.
    t.slope(x + 0.001f, y, qx, qy);
    worst_jump = std::max(worst_jump, double(std::max(std::abs(qx - sx), std::abs(qy - sy))));
    mean_change += std::abs(qx - sx);
    ++samples;
  }
  const double cell_gradient = 2.0 * t.quantisationStep() * 127.0 / SeabedTexture::kCellM;  // steepest possible
  EXPECT_LT(worst_jump, cell_gradient * 0.001 + 1e-6);
  EXPECT_GT(mean_change / samples, 0.0);  // not constant
}

TEST(SeabedTexture, RipplesSlopeAlongTheirDirection) {
  SeabedSpec spec = relief(0.0);
  spec.ripple_wavelength_m = 0.8;
  spec.ripple_slope = 0.15;
  spec.ripple_direction_rad = 0.6;
  const SeabedTexture t(spec);
  double peak = 0.0, worst_off_axis = 0.0;
  const double c = std::cos(0.6), s = std::sin(0.6);
  for (int i = 0; i < 4000; ++i) {
    const float x = 0.0113f * float(i), y = 2.0f + 0.0071f * float(i);
    float sx, sy;
    t.slope(x, y, sx, sy);
    peak = std::max(peak, std::hypot(double(sx), double(sy)));
    // The slope is parallel to the ripples' wave vector (rounded to whole waves a period).
    worst_off_axis = std::max(worst_off_axis, std::abs(-s * sx + c * sy));
  }
  EXPECT_NEAR(peak, 0.15, 0.01);
  EXPECT_LT(worst_off_axis, 0.15 * 0.05);
}

TEST(SeabedTexture, BatchedLookupsEqualSingleOnesBitForBit) {
  // slopes() must give slope()'s bits, 0 where a point is off, whatever the batch length (whole
  // vectors and a remainder), and at the table's last cell (whose right and lower neighbours wrap
  // to the first ones), at negative coordinates and periods away.
  const SeabedTexture t(relief(0.12));
  std::vector<float> x, y;
  std::vector<int32_t> on;
  const float last = float((SeabedTexture::kSize - 1 + 0.5) * SeabedTexture::kCellM);
  for (const float period : {0.0f, float(kPeriod), float(-3 * kPeriod), float(1000 * kPeriod)}) {
    x.push_back(last + period), y.push_back(last - period), on.push_back(-1);
    x.push_back(-0.001f + period), y.push_back(-0.001f), on.push_back(-1);
  }
  for (int i = 0; i < 700; ++i) {
    x.push_back(-60.0f + 0.1731f * float(i)), y.push_back(25.0f - 0.0917f * float(i));
    on.push_back(i % 7 == 3 ? 0 : -1);
  }
  for (const int n : {int(x.size()), 1, 15, 16, 17, 33}) {
    std::vector<float> sx(size_t(n), 9.0f), sy(size_t(n), 9.0f);
    t.slopes(n, x.data(), y.data(), on.data(), sx.data(), sy.data());
    int differ = 0, nonzero = 0;
    for (int i = 0; i < n; ++i) {
      float ex = 0.0f, ey = 0.0f;
      if (on[size_t(i)]) t.slope(x[size_t(i)], y[size_t(i)], ex, ey);
      differ += std::memcmp(&ex, &sx[size_t(i)], sizeof ex) != 0 || std::memcmp(&ey, &sy[size_t(i)], sizeof ey) != 0;
      nonzero += ex != 0.0f;
    }
    EXPECT_EQ(differ, 0) << n;
    EXPECT_GT(nonzero, n / 2) << n;
  }
  // A flat seabed has no table: all 0.
  const SeabedTexture flat(relief(0.0));
  std::vector<float> sx(x.size(), 9.0f), sy(x.size(), 9.0f);
  flat.slopes(int(x.size()), x.data(), y.data(), on.data(), sx.data(), sy.data());
  EXPECT_EQ(std::count(sx.begin(), sx.end(), 0.0f) + std::count(sy.begin(), sy.end(), 0.0f), long(2 * x.size()));
}

}  // namespace
}  // namespace flsim
