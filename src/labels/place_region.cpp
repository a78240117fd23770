#include "flsim/labels/place_region.h"

#include <cmath>
#include <cstdio>

namespace flsim {

int placeRegion2(double x, double y, const Isometry3& X_MA) {
  // p_A = R_MA^T (p_M - t_MA); only the planar part enters theta*.
  const Vector3 d(x - X_MA.translation().x(), y - X_MA.translation().y(), 0.0);
  const Eigen::Matrix3d& R = X_MA.linear();
  const double ax = R(0, 0) * d.x() + R(1, 0) * d.y();
  const double ay = R(0, 1) * d.x() + R(1, 1) * d.y();
  double a = std::atan2(ay, ax) + kPi / 4;
  a = std::fmod(a, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  const int r = int(a / (kPi / 2));
  return r > 3 ? 3 : r;
}

int placeRegion(const Vector3& p_M, const Isometry3& X_MA) {
  const Vector3 p_A = X_MA.inverse(Eigen::Isometry) * p_M;
  double a = std::fmod(std::atan2(p_A.y(), p_A.x()) + kPi / 4, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  const int r = int(a / (kPi / 2));
  return r > 3 ? 3 : r;
}

bool inRegion(double x, double y, const Isometry3& X_MA, int region, double max_range_m) {
  const double dx = x - X_MA.translation().x(), dy = y - X_MA.translation().y();
  return dx * dx + dy * dy <= max_range_m * max_range_m && placeRegion2(x, y, X_MA) == region;
}

std::vector<std::string> regionClassNames(const Scene& scene) {
  static const char* kSides[4] = {"px", "py", "nx", "ny"};
  const int n = numRegionClasses(scene.assets.size());
  const int width = n <= 100 ? 2 : n <= 1000 ? 3 : 4;
  std::vector<std::string> names;
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%0*d", width, 0);
  names.push_back(std::string(prefix) + "_none");
  for (size_t j = 0; j < scene.assets.size(); ++j)
    for (int r = 0; r < 4; ++r) {
      std::snprintf(prefix, sizeof prefix, "%0*d", width, regionClassId(j, r));
      names.push_back(std::string(prefix) + "_" + scene.assets[j].spec.name + "_" + kSides[r]);
    }
  return names;
}

int regionClassOfFrame(const Scene& scene, const Isometry3& X_MS, const std::vector<long>& pixels, long min_pixels,
                       double max_range_m) {
  int best = -1;
  long best_pixels = 0;
  const Vector3 p = X_MS.translation();
  for (size_t j = 0; j < scene.assets.size() && j < pixels.size(); ++j) {
    if (pixels[j] < min_pixels || pixels[j] <= best_pixels) continue;
    const Vector3 d = scene.assets[j].pose().translation() - p;
    if (std::hypot(d.x(), d.y()) > max_range_m) continue;
    best = int(j);
    best_pixels = pixels[j];
  }
  if (best < 0) return kNoneClass;
  return regionClassId(size_t(best), placeRegion(p, scene.assets[size_t(best)].pose()));
}

}  // namespace flsim
