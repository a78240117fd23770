#pragma once
// The prepared, immutable model of a closed-loop mission: the mission plan, the scene, the sonar,
// the ground-truth trajectory, the Embree scene and the renderer, the filter's map. Built once
// (the BVH and the trajectory cost ~0.1-1 s), then any number of runs (seeds, modes,
// observation sets) use it concurrently or in sequence: runMission takes it by const reference.
#include <memory>
#include <string>
#include <vector>

#include "flsim/nav/mission.h"
#include "flsim/nav/trajectory.h"
#include "flsim/pf/pf_model.h"
#include "flsim/scene/ray_scene.h"
#include "flsim/scene/scene.h"
#include "flsim/sonar/renderer.h"
#include "flsim/sonar/sonar_config.h"

namespace flsim {

class MissionSetup {
 public:
  /// Validates the mission against the scene (Error naming the leg or asset), generates the
  /// ground truth and builds the renderer. `scene` is copied; `name` labels reports ("mission1").
  MissionSetup(Mission mission, Scene scene, SonarConfig sonar, std::string name);
  MissionSetup(const MissionSetup&) = delete;
  MissionSetup& operator=(const MissionSetup&) = delete;

  const std::string& name() const { return name_; }
  const Mission& mission() const { return mission_; }
  const Scene& scene() const { return scene_; }
  const SonarConfig& sonar() const { return sonar_; }
  const Trajectory& truth() const { return truth_; }
  const SonarRenderer& renderer() const { return *renderer_; }
  /// The filter's map: every asset's pose, footprint and detector class (scene order).
  const std::vector<MapAsset>& mapAssets() const { return map_; }
  const std::vector<std::string>& detectorClasses() const { return classes_; }
  /// [m] radius of a sphere about each asset's origin that holds its mesh (and footprint): an
  /// asset whose sphere misses the sonar's view volume cannot show a pixel.
  const std::vector<double>& assetRadii() const { return radii_; }

 private:
  std::string name_;
  Mission mission_;
  Scene scene_;
  SonarConfig sonar_;
  Trajectory truth_;
  std::unique_ptr<RayScene> rays_;
  std::unique_ptr<SonarRenderer> renderer_;
  std::vector<MapAsset> map_;
  std::vector<std::string> classes_;
  std::vector<double> radii_;
};

/// Loads a mission file, its scene and (optionally, empty = Gemini 720i defaults) a sonar file.
std::unique_ptr<MissionSetup> loadMissionSetup(const std::string& mission_path, const std::string& sonar_path = "");

}  // namespace flsim
