// The inlinable math and random numbers of the particle loops.
#include "flsim/pf/pf_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flsim/geometry/pose.h"
#include "flsim/pf/pf_rng.h"

namespace flsim {
namespace {

TEST(PfMath, SinCosMatchesLibm) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> angle(-8.0, 8.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double a = angle(gen);
    double s, c;
    sinCos(a, s, c);
    worst = std::max({worst, std::abs(s - std::sin(a)), std::abs(c - std::cos(a))});
  }
  EXPECT_LT(worst, 1e-15);
  // Quadrant boundaries and the ends of the yaw range.
  for (double a : {-kPi, -kPi / 2, -kPi / 4, 0.0, kPi / 4, kPi / 2, 3 * kPi / 4, kPi - 1e-12}) {
    double s, c;
    sinCos(a, s, c);
    EXPECT_NEAR(s, std::sin(a), 1e-15) << a;
    EXPECT_NEAR(c, std::cos(a), 1e-15) << a;
  }
}

TEST(PfMath, ExpMatchesLibmForNonPositiveArguments) {
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> arg(-700.0, 0.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double x = k < 1000 ? -1e-3 * k : arg(gen);
    worst = std::max(worst, std::abs(expNonPositive(x) / std::exp(x) - 1.0));
  }
  EXPECT_LT(worst, 2e-15);
  EXPECT_EQ(expNonPositive(0.0), 1.0);
  // Far below the double range: a tiny normal number, never NaN, inf or a denormal.
  EXPECT_GT(expNonPositive(-1e6), 0.0);
  EXPECT_LT(expNonPositive(-1e6), 1e-300);
  EXPECT_EQ(std::fpclassify(expNonPositive(-1e6)), FP_NORMAL);
}

TEST(PfRng, NormalPairsHaveGaussianMoments) {
  const uint32_t key = 0x12345678u;
  const int n = 400000;
  double s1 = 0, s2 = 0, s4 = 0, prod = 0;
  int within1 = 0, within2 = 0;
  for (int i = 0; i < n; ++i) {
    float a, b;
    normalPairFromBits(batchBits(key, uint32_t(i), 0), batchBits(key, uint32_t(i), 1), a, b);
    for (double z : {double(a), double(b)}) {
      s1 += z, s2 += z * z, s4 += z * z * z * z;
      within1 += std::abs(z) < 1.0;
      within2 += std::abs(z) < 2.0;
    }
    prod += double(a) * double(b);
  }
  const double m = 2.0 * n;
  EXPECT_NEAR(s1 / m, 0.0, 0.005);   // 5 standard errors of the mean
  EXPECT_NEAR(s2 / m, 1.0, 0.01);    // variance
  EXPECT_NEAR(s4 / m, 3.0, 0.05);    // kurtosis of a Gaussian
  EXPECT_NEAR(prod / n, 0.0, 0.01);  // the two halves are uncorrelated
  EXPECT_NEAR(within1 / m, 0.682689, 0.004);
  EXPECT_NEAR(within2 / m, 0.954500, 0.003);
}

TEST(PfRng, StreamsAreReproducibleAndSeedDependent) {
  PfRng a(7), b(7), c(8);
  for (int i = 0; i < 10; ++i) {
    const uint64_t va = a.next();
    EXPECT_EQ(va, b.next());
    EXPECT_NE(va, c.next());
  }
  PfRng u(9);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    sum += x;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
}

}  // namespace
}  // namespace flsim
