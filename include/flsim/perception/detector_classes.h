#pragma once
// Detector class ids of a scene: the distinct asset class names in order of first appearance in
// the scene (assets may share a class). The same rule as the dataset's labels, so a detector
// trained on `flsim dataset` output speaks these ids.
#include <string>
#include <vector>

#include "flsim/scene/scene.h"

namespace flsim {

/// Distinct class names, index = class id.
std::vector<std::string> detectorClassNames(const Scene& scene);
/// The class id of every asset (scene order).
std::vector<int> assetDetectorClasses(const Scene& scene);

}  // namespace flsim
