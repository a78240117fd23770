#include "flsim/perception/detector_classes.h"

#include <algorithm>

namespace flsim {

std::vector<std::string> detectorClassNames(const Scene& scene) {
  std::vector<std::string> names;
  for (const AssetModel& a : scene.assets)
    if (std::find(names.begin(), names.end(), a.spec.class_name) == names.end()) names.push_back(a.spec.class_name);
  return names;
}

std::vector<int> assetDetectorClasses(const Scene& scene) {
  const std::vector<std::string> names = detectorClassNames(scene);
  std::vector<int> ids;
  for (const AssetModel& a : scene.assets)
    ids.push_back(int(std::find(names.begin(), names.end(), a.spec.class_name) - names.begin()));
  return ids;
}

}  // namespace flsim
