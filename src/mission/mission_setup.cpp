#include "flsim/mission/mission_setup.h"

#include <algorithm>
#include <cmath>

#include "flsim/perception/detector_classes.h"
#include "flsim/sonar/sonar_config_yaml.h"

namespace flsim {

MissionSetup::MissionSetup(Mission mission, Scene scene, SonarConfig sonar, std::string name)
    : name_(std::move(name)), mission_(std::move(mission)), scene_(std::move(scene)), sonar_(std::move(sonar)) {
  sonar_.validate("sonar");
  mission_.validate();
  mission_.checkAgainst(scene_);
  truth_ = generateTrajectory(mission_, scene_);
  rays_ = std::make_unique<RayScene>(scene_);
  // Absorption is evaluated at the vehicle's depth (it varies by a few per cent over the plant).
  const double depth_m = -(scene_.seabedZ() + mission_.altitude_m);
  renderer_ = std::make_unique<SonarRenderer>(*rays_, sonar_, scene_.description.water, std::max(depth_m, 0.0));
  classes_ = detectorClassNames(scene_);
  const std::vector<int> ids = assetDetectorClasses(scene_);
  for (size_t j = 0; j < scene_.assets.size(); ++j) {
    const AssetModel& a = scene_.assets[j];
    MapAsset m;
    m.name = a.spec.name;
    m.X_MA = a.pose();
    m.footprint_m = a.footprint_m;
    m.class_id = ids[j];
    map_.push_back(m);
    double r = 0.5 * a.footprint_m.norm();
    for (const Eigen::Vector3f& v : a.mesh.vertices) r = std::max(r, double(v.norm()));
    radii_.push_back(r);
  }
}

std::unique_ptr<MissionSetup> loadMissionSetup(const std::string& mission_path, const std::string& sonar_path) {
  Mission mission = loadMission(mission_path);
  Scene scene = loadScene(mission.scene_path);
  SonarConfig sonar = sonar_path.empty() ? SonarConfig{} : loadSonarConfig(sonar_path);
  std::string name = mission_path;
  const size_t slash = name.find_last_of('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
  return std::make_unique<MissionSetup>(std::move(mission), std::move(scene), std::move(sonar), name);
}

}  // namespace flsim
