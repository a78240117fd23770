#include "flsim/labels/obb_from_pixels.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace flsim {

std::vector<long> assetPixelCounts(const SonarFrame& f, size_t assets) {
  std::vector<long> counts(assets, 0);
  // Asset pixels are a small share of a frame: blocks without any (no id above the seabed's,
  // found by a max that vectorises) are skipped whole.
  constexpr size_t kBlock = 64;
  const uint16_t* ids = f.fan_instance.data();
  const size_t n = f.fan_instance.size();
  for (size_t b = 0; b < n; b += kBlock) {
    const size_t e = std::min(n, b + kBlock);
    uint16_t top = 0;
    for (size_t i = b; i < e; ++i) top = std::max(top, ids[i]);
    if (top < 2) continue;
    for (size_t i = b; i < e; ++i)
      if (ids[i] >= 2 && size_t(ids[i] - 2) < assets) ++counts[size_t(ids[i] - 2)];
  }
  return counts;
}

Obb minAreaObb(const std::vector<cv::Point2f>& points) {
  const cv::RotatedRect rr = cv::minAreaRect(points);
  Obb obb;
  obb.center = Vector2(rr.center.x, rr.center.y);
  double angle = degToRad(rr.angle);
  while (angle >= kPi / 2) angle -= kPi;
  while (angle < -kPi / 2) angle += kPi;
  obb.angle = angle;
  obb.size = Vector2(rr.size.width, rr.size.height);
  obb.in_view = true;
  obb.updateCorners();
  return obb;
}

std::optional<Obb> obbFromPixels(const SonarFrame& f, uint16_t instance_id, long min_pixels) {
  // Boundary pixels suffice for the hull; their four corners make the rectangle enclose the
  // pixel squares.
  std::vector<cv::Point2f> pts;
  long count = 0;
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u) {
      const size_t p = size_t(v) * f.width + u;
      if (f.fan_instance[p] != instance_id) continue;
      ++count;
      const bool interior = u > 0 && v > 0 && u + 1 < f.width && v + 1 < f.height &&
                            f.fan_instance[p - 1] == instance_id && f.fan_instance[p + 1] == instance_id &&
                            f.fan_instance[p - size_t(f.width)] == instance_id &&
                            f.fan_instance[p + size_t(f.width)] == instance_id;
      if (interior) continue;
      for (int c = 0; c < 4; ++c) pts.emplace_back(float(u + (c & 1)), float(v + (c >> 1)));
    }
  if (count < std::max(1L, min_pixels)) return std::nullopt;
  return minAreaObb(pts);
}

}  // namespace flsim
