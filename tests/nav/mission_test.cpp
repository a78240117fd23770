// Mission files: strict keys, validated values, errors naming file, key and value.
#include "flsim/nav/mission.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "flsim/scene/scene.h"
#include "flsim/util/error.h"
#include "nav_test_util.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

const char* kGood = R"(
scene: plant.yaml
start: {x: -14, y: -12, yaw_deg: 40}
cruise_speed_mps: 0.5
ins_rate_hz: 20
sonar_rate_hz: 5
altitude_m: 3
limits: {max_speed_mps: 1.2, max_turn_rate_deg_s: 8, max_accel_mps2: 0.2, max_turn_accel_deg_s2: 4}
ins: {velocity_noise_mps: 0.02, heading_bias_deg: 0.3}
legs:
  - inspect: {asset: manifold, standoff_m: 7, corner_radius_m: 2, laps: 2, direction: cw}
  - goto: {x: 10, y: -10}
  - return
  - return: {}
)";

Mission parse(const std::string& text) {
  return parseMission(YAML::Load(text), "m.yaml:", "/data/scenes");
}

// The error message of parsing (and validating) `text`, or "" when it is accepted.
std::string errorOf(const std::string& text) {
  try {
    Mission m = parse(text);
    m.source = "m.yaml";
    m.validate();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Mission, ParsesEveryKey) {
  const Mission m = parse(kGood);
  EXPECT_EQ(m.scene_path, "/data/scenes/plant.yaml");
  EXPECT_DOUBLE_EQ(m.start.x, -14.0);
  EXPECT_DOUBLE_EQ(m.start.y, -12.0);
  EXPECT_NEAR(m.start.yaw, degToRad(40.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.cruise_speed_mps, 0.5);
  EXPECT_EQ(m.insSamplesPerSonarFrame(), 4);
  EXPECT_DOUBLE_EQ(m.altitude_m, 3.0);
  EXPECT_DOUBLE_EQ(m.limits.max_speed_mps, 1.2);
  EXPECT_NEAR(m.limits.max_turn_rate_rad_s, degToRad(8.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.limits.max_accel_mps2, 0.2);
  EXPECT_NEAR(m.limits.max_turn_accel_rad_s2, degToRad(4.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.ins.velocity_noise_mps, 0.02);
  EXPECT_NEAR(m.ins.heading_bias_rad, degToRad(0.3), 1e-12);
  EXPECT_DOUBLE_EQ(m.ins.velocity_bias_mps, InsConfig{}.velocity_bias_mps);  // default kept
  ASSERT_EQ(m.legs.size(), 4u);
  EXPECT_EQ(m.legs[0].type, LegType::kInspect);
  EXPECT_EQ(m.legs[0].asset, "manifold");
  EXPECT_DOUBLE_EQ(m.legs[0].standoff_m, 7.0);
  EXPECT_DOUBLE_EQ(m.legs[0].corner_radius_m, 2.0);
  EXPECT_EQ(m.legs[0].laps, 2);
  EXPECT_EQ(m.legs[0].direction, LoopDirection::kCw);
  EXPECT_EQ(m.legs[0].where, "m.yaml: legs[0]");
  EXPECT_EQ(m.legs[1].type, LegType::kGoto);
  EXPECT_EQ(m.legs[1].target_m, Vector2(10.0, -10.0));
  EXPECT_EQ(m.legs[2].type, LegType::kReturn);
  EXPECT_EQ(m.legs[3].type, LegType::kReturn);
  EXPECT_NO_THROW(m.validate());
}

TEST(Mission, RejectsUnknownKeys) {
  EXPECT_NE(errorOf(replaced(kGood, "altitude_m: 3", "altitude_m: 3\nspeed: 2")).find("m.yaml: speed: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "laps: 2", "lapz: 2")).find("m.yaml: legs[0].inspect.lapz: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "max_accel_mps2", "max_acc_mps2")).find("limits.max_acc_mps2: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "goto: {x: 10", "fly: {x: 10")).find("legs[1]: unknown leg type 'fly'"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "goto: {x: 10, y: -10}", "goto: {x: 10, y: -10, z: 1}"))
                .find("legs[1].goto.z: unknown key"),
            std::string::npos);
}

TEST(Mission, RejectsImpossibleValues) {
  const std::string neg = errorOf(replaced(kGood, "cruise_speed_mps: 0.5", "cruise_speed_mps: -0.5"));
  EXPECT_NE(neg.find("m.yaml: cruise_speed_mps: must be a positive number, got -0.5"), std::string::npos) << neg;
  const std::string nan = errorOf(replaced(kGood, "altitude_m: 3", "altitude_m: .nan"));
  EXPECT_NE(nan.find("m.yaml: altitude_m: must be finite"), std::string::npos) << nan;
  const std::string fast = errorOf(replaced(kGood, "cruise_speed_mps: 0.5", "cruise_speed_mps: 1.5"));
  EXPECT_NE(fast.find("cruise_speed_mps: 1.5 exceeds limits.max_speed_mps 1.2"), std::string::npos) << fast;
  const std::string rate = errorOf(replaced(kGood, "sonar_rate_hz: 5", "sonar_rate_hz: 3"));
  EXPECT_NE(rate.find("sonar_rate_hz: ins_rate_hz / sonar_rate_hz must be a whole number, got 20 / 3"),
            std::string::npos)
      << rate;
  EXPECT_NE(errorOf(replaced(kGood, "standoff_m: 7", "standoff_m: 0")).find("legs[0].inspect.standoff_m"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "corner_radius_m: 2", "corner_radius_m: 9"))
                .find("legs[0].inspect.corner_radius_m: must be in [0, standoff_m = 7], got 9"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "laps: 2", "laps: 0")).find("legs[0].inspect.laps: must be in [1, 1000], got 0"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "laps: 2", "laps: 1.5")).find("legs[0].inspect.laps: expected a whole number"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "direction: cw", "direction: left"))
                .find("legs[0].inspect.direction: expected cw or ccw, got 'left'"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "max_turn_rate_deg_s: 8", "max_turn_rate_deg_s: 0"))
                .find("limits.max_turn_rate_deg_s: must be in [0.1, 360], got 0"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "velocity_noise_mps: 0.02", "velocity_noise_mps: -1"))
                .find("ins.velocity_noise_mps: must be in [0, 10], got -1"),
            std::string::npos);
  // Bounded, in the units of the file: far outside, the trajectory's sampling ran out of memory
  // (a turn rate of 1e-300), precision (a goto 1e12 m away, a yaw of 1e300 deg), or the dead
  // reckoning became 300-digit numbers.
  const std::vector<std::pair<std::string, std::string>> bounded = {
      {replaced(kGood, "max_turn_rate_deg_s: 8", "max_turn_rate_deg_s: 1e-300"),
       "limits.max_turn_rate_deg_s: must be in [0.1, 360], got 1e-300"},
      {replaced(kGood, "max_turn_accel_deg_s2: 4", "max_turn_accel_deg_s2: 1e-300"),
       "limits.max_turn_accel_deg_s2: must be in [0.1, 3600], got 1e-300"},
      {replaced(kGood, "x: 10, y: -10", "x: 1e12, y: -10"), "legs[1].goto.x: must be in [-100000, 100000]"},
      {replaced(kGood, "standoff_m: 7", "standoff_m: 1e9"), "legs[0].inspect.standoff_m: must be in [0, 1000]"},
      {replaced(kGood, "yaw_deg: 40", "yaw_deg: 1e300"), "start.yaw_deg: must be in [-360, 360], got 1e+300"},
      {replaced(kGood, "heading_bias_deg: 0.3", "heading_bias_deg: -1"),
       "ins.heading_bias_deg: must be in [0, 90], got -1"},
      {replaced(kGood, "velocity_noise_mps: 0.02", "velocity_noise_mps: 1e300"),
       "ins.velocity_noise_mps: must be in [0, 10]"},
  };
  for (const auto& [text, message] : bounded)
    EXPECT_NE(errorOf(text).find(message), std::string::npos) << errorOf(text);
  EXPECT_NE(errorOf(replaced(kGood, "{x: -14, y: -12, yaw_deg: 40}", "{x: -14, yaw_deg: 40}"))
                .find("start.y: required key is missing"),
            std::string::npos);
  EXPECT_NE(
      errorOf(replaced(kGood, "x: 10, y: -10", "x: ten, y: -10")).find("legs[1].goto.x: expected a number, got 'ten'"),
      std::string::npos);
}

// An altitude the seabed's depth puts above the sea surface (z > 0) is caught against the scene.
TEST(Mission, AltitudeAboveTheSurfaceIsRejectedAgainstTheScene) {
  Scene scene;
  scene.description.seabed.depth_m = 30.0;
  Mission m = parse(kGood);
  m.source = "m.yaml";
  m.altitude_m = 100.0;
  try {
    m.checkAgainst(scene);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: altitude_m: 100 m puts the vehicle above the sea surface"),
              std::string::npos)
        << e.what();
  }
}

TEST(Mission, RejectsMissingSceneAndLegs) {
  EXPECT_NE(errorOf(replaced(kGood, "scene: plant.yaml\n", "")).find("m.yaml: scene: required key is missing"),
            std::string::npos);
  const std::string text = kGood;
  EXPECT_NE(errorOf(text.substr(0, text.find("legs:"))).find("m.yaml: legs: required key is missing"),
            std::string::npos);
  EXPECT_NE(errorOf(text.substr(0, text.find("legs:")) + "legs: []\n").find("legs: a mission needs at least one leg"),
            std::string::npos);
}

TEST(Mission, UnknownAssetNamesTheLegAndTheScene) {
  Mission m = parse(replaced(kGood, "asset: manifold", "asset: manifould"));
  const Scene scene = test::makeTestScene();
  try {
    m.checkAgainst(scene);
    FAIL() << "accepted an unknown asset";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("m.yaml: legs[0].inspect.asset: no asset 'manifould'"), std::string::npos) << what;
    EXPECT_NE(what.find("assets: box, post"), std::string::npos) << what;
  }
  EXPECT_THROW(generateTrajectory(m, scene), Error);
}

TEST(Mission, LoadMissionNamesTheFileAndResolvesTheScene) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("flsim_mission_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "bad.yaml";
  std::ofstream(file) << replaced(kGood, "altitude_m: 3", "altitude_m: -3");
  try {
    loadMission(file.string());
    FAIL() << "accepted a negative altitude";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ": altitude_m: must be a positive number, got -3"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "good.yaml") << kGood;
  const Mission m = loadMission((dir / "good.yaml").string());
  EXPECT_EQ(m.scene_path, (dir / "plant.yaml").string());
  EXPECT_EQ(m.source, (dir / "good.yaml").string());
  // The scene file does not exist there: loading it fails naming the file.
  try {
    loadScene(m.scene_path);
    FAIL() << "loaded a missing scene";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(m.scene_path), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadMission((dir / "absent.yaml").string()), Error);
  fs::remove_all(dir);
}

TEST(Mission, ShippedMissionsLoad) {
  const std::string root = FLSIM_SOURCE_DIR;
  const char* assets[] = {"manifold", "plet", "protection_cover"};
  for (int i = 1; i <= 3; ++i) {
    const Mission m = loadMission(root + "/scenes/mission" + std::to_string(i) + ".yaml");
    EXPECT_EQ(fs::path(m.scene_path).filename(), "plant.yaml");
    ASSERT_FALSE(m.legs.empty());
    EXPECT_EQ(m.legs[0].type, LegType::kInspect);
    EXPECT_EQ(m.legs[0].asset, assets[i - 1]);
    EXPECT_EQ(m.legs.back().type, LegType::kReturn);
  }
}

}  // namespace
}  // namespace flsim
