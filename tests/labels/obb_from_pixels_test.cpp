#include "flsim/labels/obb_from_pixels.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace flsim {
namespace {

// A frame whose instance map holds one filled rotated rectangle of instance 2.
SonarFrame frameWithBox(const Vector2& c, double angle, double w, double h) {
  SonarFrame f;
  f.resize(4, 4, 440, 512);
  Obb truth;
  truth.center = c, truth.angle = angle, truth.size = Vector2(w, h);
  truth.updateCorners();
  std::vector<cv::Point> poly;
  for (const auto& p : truth.corners) poly.emplace_back(int(std::lround(p.x())), int(std::lround(p.y())));
  cv::Mat ids(f.height, f.width, CV_16UC1, f.fan_instance.data());
  cv::fillConvexPoly(ids, poly, cv::Scalar(2));
  return f;
}

TEST(ObbFromPixels, RecoversARotatedBox) {
  for (double deg : {-80.0, -30.0, 0.0, 20.0, 45.0, 75.0}) {
    const double a = degToRad(deg);
    const SonarFrame f = frameWithBox(Vector2(200, 300), a, 60, 24);
    const auto obb = obbFromPixels(f, 2, 10);
    ASSERT_TRUE(obb.has_value());
    EXPECT_NEAR(obb->center.x(), 200, 1.5);
    EXPECT_NEAR(obb->center.y(), 300, 1.5);
    EXPECT_GE(obb->angle, -kPi / 2);
    EXPECT_LT(obb->angle, kPi / 2);
    // Same box up to a quarter turn with swapped sides: compare the long side's direction.
    const bool long_first = obb->size.x() >= obb->size.y();
    const double long_dir = long_first ? obb->angle : obb->angle + kPi / 2;
    EXPECT_LT(std::abs(std::sin(long_dir - a)), std::sin(degToRad(3.0))) << deg;
    EXPECT_NEAR(obb->size.maxCoeff(), 60, 3.0);
    EXPECT_NEAR(obb->size.minCoeff(), 24, 3.0);
  }
}

TEST(ObbFromPixels, EnclosesEveryPixel) {
  const SonarFrame f = frameWithBox(Vector2(100, 100), 0.3, 40, 10);
  const auto obb = obbFromPixels(f, 2);
  ASSERT_TRUE(obb.has_value());
  const Vector2 e1(std::cos(obb->angle), std::sin(obb->angle)), e2(-e1.y(), e1.x());
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u)
      if (f.fan_instance[size_t(v) * f.width + u] == 2) {
        const Vector2 d = Vector2(u + 0.5, v + 0.5) - obb->center;
        EXPECT_LE(std::abs(d.dot(e1)), obb->size.x() / 2 + 1e-3);
        EXPECT_LE(std::abs(d.dot(e2)), obb->size.y() / 2 + 1e-3);
      }
}

TEST(ObbFromPixels, CountsAndThreshold) {
  const SonarFrame f = frameWithBox(Vector2(100, 100), 0.0, 10, 10);
  const auto counts = assetPixelCounts(f, 2);
  EXPECT_NEAR(double(counts[0]), 100.0, 25.0);
  EXPECT_EQ(counts[1], 0);
  EXPECT_FALSE(obbFromPixels(f, 3).has_value());
  EXPECT_FALSE(obbFromPixels(f, 2, 1000).has_value());
}

}  // namespace
}  // namespace flsim
