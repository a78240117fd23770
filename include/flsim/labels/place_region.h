#pragma once
// Place regions (DESIGN.md "Labels"): the space around each asset is cut into four quadrants
// by the direction of the sonar seen from the asset, theta* = atan2(p_A.y, p_A.x) with p_A the
// sonar position in the asset frame; region r = floor(((theta* + pi/4) mod 2 pi) / (pi/2)):
// 0 faces the asset's +x side, 1 its +y side, 2 -x, 3 -y. Class 0 is `none`; asset j
// (0-based, scene order) region r is class 1 + 4j + r, 4K + 1 classes in all.
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/scene/scene.h"

namespace flsim {

constexpr int kNoneClass = 0;
constexpr int regionClassId(size_t asset, int region) {
  return 1 + 4 * int(asset) + region;
}
constexpr int numRegionClasses(size_t assets) {
  return 1 + 4 * int(assets);
}
/// Asset index of a region class (class >= 1).
constexpr size_t regionClassAsset(int class_id) {
  return size_t((class_id - 1) / 4);
}
constexpr int regionClassRegion(int class_id) {
  return (class_id - 1) % 4;
}

/// Region 0..3 of a sonar at map position `p_M` around the asset at X_MA.
int placeRegion(const Vector3& p_M, const Isometry3& X_MA);
/// Same from a 2-D position (the filter's particles): only x, y and the asset yaw matter.
int placeRegion2(double x, double y, const Isometry3& X_MA);

/// True when a sonar at (x, y) lies within `max_range_m` of the asset (horizontally) and in
/// `region` around it: the membership test of the PRec observation (Algorithm 2).
bool inRegion(double x, double y, const Isometry3& X_MA, int region, double max_range_m);

/// Class names whose sorted order is the class-id order (Ultralytics orders classify classes
/// by folder name): "00_none", "01_<asset>_px", "02_<asset>_py", ... with the region suffixes
/// px, py, nx, ny for the +x, +y, -x, -y sides. The prefix width grows with the class count.
std::vector<std::string> regionClassNames(const Scene& scene);

/// The region class of a rendered frame. The rule: among assets with at least `min_pixels`
/// echo pixels in the frame (`pixels[j]`) whose origin lies within `max_range_m` of the sonar,
/// the one with the most pixels names the class (ties: lower index); none visible -> class 0.
int regionClassOfFrame(const Scene& scene, const Isometry3& X_MS, const std::vector<long>& pixels, long min_pixels,
                       double max_range_m);

}  // namespace flsim
