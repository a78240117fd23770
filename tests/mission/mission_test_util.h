#pragma once
// Missions for the tests: the shipped mission 1 and a short inspection built from YAML text,
// rendered with a reduced sonar (128 beams x 16 elevation rays) so a whole mission runs in about
// a second. Simulated perception only needs the instance map, which a reduced sonar still fills.
#include <memory>
#include <string>

#include "flsim/mission/mission_setup.h"
#include "flsim/nav/mission.h"
#include "flsim/util/yaml_reader.h"

namespace flsim::testing {

inline SonarConfig reducedSonar() {
  SonarConfig s;
  s.num_beams = 128;
  s.elevation_rays = 16;
  return s;
}

inline std::string scenesDir() {
  return std::string(FLSIM_SOURCE_DIR) + "/scenes";
}

inline std::unique_ptr<MissionSetup> setupFromYaml(const std::string& yaml, const std::string& name) {
  Mission m = parseMission(YAML::Load(yaml), name + ".yaml:", scenesDir());
  Scene scene = loadScene(m.scene_path);
  return std::make_unique<MissionSetup>(std::move(m), std::move(scene), reducedSonar(), name);
}

/// One lap around the wellhead from a start 12 m from it (about 150 s, 770 frames).
inline std::unique_ptr<MissionSetup> shortMission() {
  return setupFromYaml(R"(
scene: plant.yaml
start: {x: 5, y: 5, yaw_deg: 30}
legs:
  - inspect: {asset: wellhead, standoff_m: 7, laps: 1, direction: cw}
)",
                       "short");
}

/// A 14 m pass beside the wellhead (about 40 s, 200 frames): the cheapest mission with detections.
inline std::unique_ptr<MissionSetup> tinyMission() {
  return setupFromYaml(R"(
scene: plant.yaml
start: {x: 10, y: 2, yaw_deg: 90}
legs:
  - goto: {x: 10, y: 16}
)",
                       "tiny");
}

inline std::unique_ptr<MissionSetup> mission1() {
  Mission m = loadMission(scenesDir() + "/mission1.yaml");
  Scene scene = loadScene(m.scene_path);
  return std::make_unique<MissionSetup>(std::move(m), std::move(scene), reducedSonar(), "mission1");
}

}  // namespace flsim::testing
