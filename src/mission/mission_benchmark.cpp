#include "flsim/mission/mission_benchmark.h"

#include <cmath>

#include "flsim/perception/detector_classes.h"
#include "flsim/util/error.h"

namespace flsim {

PfBenchResult benchmarkPfOnScene(const Scene& scene, const SonarConfig& sonar, size_t particles, int updates,
                                 int rounds, Pose2* pose_out) {
  require(!scene.assets.empty(), "pf bench: the scene has no assets");
  std::vector<MapAsset> map;
  const std::vector<int> ids = assetDetectorClasses(scene);
  for (size_t j = 0; j < scene.assets.size(); ++j)
    map.push_back({scene.assets[j].spec.name, scene.assets[j].pose(), scene.assets[j].footprint_m, ids[j]});
  const PfModel model(map, ProjectionModel(sonar), sonar.mountPose(), PfParams{});
  const double z = scene.seabedZ() + 3.0;
  Pose2 best = Pose2{};
  int best_count = -1;
  for (const MapAsset& target : map) {
    const Vector3 c = target.X_MA.translation();
    for (int ring = 0; ring < 5; ++ring)
      for (int k = 0; k < 36; ++k)
        for (int dyaw = -40; dyaw <= 40; dyaw += 10) {
          const double r = 8.0 + 2.0 * ring, a = 2 * kPi * k / 36;
          const Pose2 v{c.x() - r * std::cos(a), c.y() - r * std::sin(a), wrapAngle(a + degToRad(dyaw))};
          const Isometry3 X_MS = v.toIsometry(z) * model.mount();
          int count = 0;
          for (const MapAsset& m : map) count += projectObb(X_MS, m.X_MA, m.footprint_m, model.projection()).in_view;
          if (count > best_count) best_count = count, best = v;
        }
  }
  if (pose_out) *pose_out = best;
  return benchmarkPfUpdate(model, best, z, particles, updates, rounds);
}

}  // namespace flsim
