// loadScene: the default plant, and every kind of bad scene file rejected with a message that
// names the file, key and value.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "flsim/scene/ray_scene.h"
#include "flsim/scene/scene.h"
#include "flsim/util/error.h"
#include "flsim/util/image_io.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

const std::string kBoxMesh = std::string(FLSIM_SOURCE_DIR) + "/tests/fixtures/meshes/box.obj";

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(LoadScene, Plant) {
  const Scene s = loadScene(std::string(FLSIM_SOURCE_DIR) + "/scenes/plant.yaml");
  ASSERT_EQ(s.assets.size(), 4u);
  const char* names[] = {"manifold", "wellhead", "protection_cover", "plet"};
  const double xs[] = {0, 17, 92, -24}, ys[] = {0, 10, -38, 98}, yaws_deg[] = {20, -35, 50, 75};
  for (size_t j = 0; j < 4; ++j) {
    const AssetModel& a = s.assets[j];
    EXPECT_EQ(a.spec.name, names[j]);
    EXPECT_EQ(a.spec.class_name, names[j]);
    EXPECT_EQ(s.assetIndex(names[j]), j);
    EXPECT_GT(a.mesh.triangles.size(), 12u) << names[j];
    // Footprint from the mesh: its x-y extent, a few metres for every asset of the plant.
    EXPECT_GE(a.footprint_m.x(), 2.0) << names[j];
    EXPECT_LE(a.footprint_m.x(), 8.0) << names[j];
    EXPECT_GE(a.footprint_m.y(), 2.0) << names[j];
    EXPECT_LE(a.footprint_m.y(), 8.0) << names[j];
    EXPECT_NEAR(a.footprint_m.x(), double(a.mesh.max().x() - a.mesh.min().x()), 1e-6);
    EXPECT_NEAR(a.footprint_m.y(), double(a.mesh.max().y() - a.mesh.min().y()), 1e-6);
    EXPECT_DOUBLE_EQ(a.spec.pose.x, xs[j]);
    EXPECT_DOUBLE_EQ(a.spec.pose.y, ys[j]);
    EXPECT_NEAR(a.spec.pose.yaw, yaws_deg[j] * kPi / 180.0, 1e-12);  // radians inside
    EXPECT_DOUBLE_EQ(a.spec.pose.z, -30.0);                          // defaults to the seabed
    EXPECT_DOUBLE_EQ(a.spec.pose.roll, 0.0);
    EXPECT_DOUBLE_EQ(a.spec.pose.pitch, 0.0);
    EXPECT_NEAR(a.pose().translation().z(), -30.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(s.description.seabed.depth_m, 30.0);
  EXPECT_DOUBLE_EQ(s.seabedZ(), -30.0);
  EXPECT_NEAR(s.description.seabed.ripple_direction_rad, 35.0 * kPi / 180.0, 1e-12);
  EXPECT_EQ(s.description.seabed.texture_seed, 7u);
  EXPECT_EQ(s.description.materials.size(), 3u);
  EXPECT_DOUBLE_EQ(s.assets[0].material.reflectivity, 0.9);   // steel
  EXPECT_DOUBLE_EQ(s.assets[2].material.reflectivity, 0.55);  // grp
  EXPECT_THROW(s.assetIndex("nothing"), Error);
}

class BadScene : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / ("flsim_scene_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text, const std::string& name = "scene.yaml") {
    const std::string path = (dir_ / name).string();
    std::ofstream f(path);
    f << text;
    return path;
  }
  // The message loadScene throws for `text`; fails the test when it throws nothing.
  std::string errorOf(const std::string& text) {
    path_ = write(text);
    try {
      loadScene(path_);
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no flsim::Error for:\n" << text;
    return "";
  }
  std::string asset(const std::string& extra = "", const std::string& name = "box") const {
    return "  - name: " + name + "\n    mesh: " + kBoxMesh + "\n    pose: {x: 1, y: 2, yaw_deg: 90}\n" + extra;
  }

  fs::path dir_;
  std::string path_;
};

TEST_F(BadScene, GoodMinimalSceneLoads) {
  // Baseline for the failures below: the same text without the fault loads.
  const Scene s = loadScene(write("seabed: {depth_m: 12}\nassets:\n" + asset()));
  ASSERT_EQ(s.assets.size(), 1u);
  EXPECT_DOUBLE_EQ(s.assets[0].spec.pose.z, -12.0);
  EXPECT_NEAR(s.assets[0].spec.pose.yaw, kPi / 2, 1e-12);
  EXPECT_NEAR(s.assets[0].footprint_m.x(), 2.0, 1e-6);
  EXPECT_NEAR(s.assets[0].footprint_m.y(), 1.0, 1e-6);
  EXPECT_EQ(s.assets[0].spec.class_name, "box");  // class defaults to the name
}

TEST_F(BadScene, AssetZDefaultsToMinusDepthRegardlessOfKeyOrder) {
  const Scene s = loadScene(write("assets:\n" + asset() + "seabed: {depth_m: 12}\n"));
  EXPECT_DOUBLE_EQ(s.assets[0].spec.pose.z, -12.0);
}

TEST_F(BadScene, ExplicitZScaleFootprintAndRelativeMesh) {
  fs::copy_file(kBoxMesh, dir_ / "local_box.obj");
  const Scene s =
      loadScene(write("assets:\n"
                      "  - {name: a, mesh: local_box.obj, pose: {x: 0, y: 0, z: -3.5}, scale: 2}\n"
                      "  - {name: b, mesh: local_box.obj, pose: [1, 2, -4, 45], footprint_m: [7, 3]}\n"));
  ASSERT_EQ(s.assets.size(), 2u);
  EXPECT_DOUBLE_EQ(s.assets[0].spec.pose.z, -3.5);
  EXPECT_NEAR(s.assets[0].footprint_m.x(), 4.0, 1e-5);  // scaled mesh extent
  EXPECT_NEAR(s.assets[0].footprint_m.y(), 2.0, 1e-5);
  EXPECT_NEAR(s.assets[0].mesh.max().z(), 4.0, 1e-5);
  EXPECT_DOUBLE_EQ(s.assets[1].footprint_m.x(), 7.0);  // explicit footprint wins
  EXPECT_DOUBLE_EQ(s.assets[1].footprint_m.y(), 3.0);
  EXPECT_DOUBLE_EQ(s.assets[1].spec.pose.z, -4.0);
  EXPECT_NEAR(s.assets[1].spec.pose.yaw, kPi / 4, 1e-12);
}

TEST_F(BadScene, UnknownTopLevelKey) {
  const std::string msg = errorOf("colour: red\nassets:\n" + asset());
  EXPECT_TRUE(contains(msg, "colour")) << msg;
  EXPECT_TRUE(contains(msg, path_)) << msg;
}

TEST_F(BadScene, UnknownAssetKey) {
  const std::string msg = errorOf("assets:\n" + asset("    colour: yellow\n"));
  EXPECT_TRUE(contains(msg, "assets[0].colour")) << msg;
  EXPECT_TRUE(contains(msg, path_)) << msg;
}

TEST_F(BadScene, UnknownKeyInSecondAssetPose) {
  const std::string msg =
      errorOf("assets:\n" + asset() + "  - name: b\n    mesh: " + kBoxMesh + "\n    pose: {x: 1, y: 2, yaw: 3}\n");
  EXPECT_TRUE(contains(msg, "assets[1].pose.yaw")) << msg;
}

TEST_F(BadScene, UnknownSeabedKey) {
  const std::string msg = errorOf("seabed: {depth_m: 20, dpeth_m: 3}\n");
  EXPECT_TRUE(contains(msg, "seabed.dpeth_m")) << msg;
}

TEST_F(BadScene, MalformedYaml) {
  const std::string msg = errorOf("assets:\n  - name: [unclosed\n    mesh: x\n");
  EXPECT_TRUE(contains(msg, path_)) << msg;
  EXPECT_TRUE(contains(msg, "line")) << msg;
}

TEST_F(BadScene, NotAMappingNamesFileOnce) {
  // A scene file that is a list: "<path>: expected a mapping ...", formatted like every other
  // message ("<file>: <key>: <reason>"), without a doubled colon.
  const std::string msg = errorOf("- just\n- a list\n");
  EXPECT_EQ(msg.rfind(path_ + ": ", 0), 0u) << msg;
  EXPECT_EQ(msg.find("::"), std::string::npos) << msg;
  EXPECT_TRUE(contains(msg, "mapping")) << msg;
}

TEST_F(BadScene, MissingMeshFile) {
  const std::string msg = errorOf("assets:\n  - {name: a, mesh: meshes/missing_part.obj, pose: {x: 0, y: 0}}\n");
  const std::string mesh = (dir_ / "meshes" / "missing_part.obj").lexically_normal().string();
  EXPECT_TRUE(contains(msg, mesh)) << msg;
  EXPECT_TRUE(contains(msg, "assets[0].mesh")) << msg;
}

TEST_F(BadScene, UnknownMaterial) {
  const std::string msg = errorOf("materials: {steel: 0.9}\nassets:\n" + asset("    material: unobtainium\n"));
  EXPECT_TRUE(contains(msg, "assets[0].material")) << msg;
  EXPECT_TRUE(contains(msg, "unobtainium")) << msg;
}

TEST_F(BadScene, MaterialDefinedTwice) {
  const std::string msg = errorOf("materials: {steel: 0.9, grp: 0.5, steel: 0.7}\n");
  EXPECT_TRUE(contains(msg, "materials.steel: key given twice")) << msg;
}

TEST_F(BadScene, BadMaterialValue) {
  const std::string msg = errorOf("materials: {steel: {reflectivity: 1.5}}\n");
  EXPECT_TRUE(contains(msg, "materials.steel.reflectivity")) << msg;
  EXPECT_TRUE(contains(msg, "1.5")) << msg;
}

TEST_F(BadScene, NanPose) {
  const std::string msg = errorOf("assets:\n  - {name: a, mesh: " + kBoxMesh + ", pose: {x: .nan, y: 0}}\n");
  EXPECT_TRUE(contains(msg, "assets[0].pose.x")) << msg;
  EXPECT_TRUE(contains(msg, "finite")) << msg;
}

TEST_F(BadScene, InfPoseInList) {
  const std::string msg = errorOf("assets:\n  - {name: a, mesh: " + kBoxMesh + ", pose: [0, 0, -30, .inf]}\n");
  EXPECT_TRUE(contains(msg, "assets[0].pose[3]")) << msg;
}

TEST_F(BadScene, PoseListWrongLength) {
  const std::string msg = errorOf("assets:\n  - {name: a, mesh: " + kBoxMesh + ", pose: [0, 0, -30]}\n");
  EXPECT_TRUE(contains(msg, "assets[0].pose")) << msg;
}

TEST_F(BadScene, NegativeDepth) {
  const std::string msg = errorOf("seabed: {depth_m: -5}\nassets:\n" + asset());
  EXPECT_TRUE(contains(msg, "seabed.depth_m")) << msg;
  EXPECT_TRUE(contains(msg, "-5")) << msg;
}

TEST_F(BadScene, DuplicateAssetNames) {
  const std::string msg = errorOf("assets:\n" + asset() + asset());
  EXPECT_TRUE(contains(msg, "assets[1].name")) << msg;
  EXPECT_TRUE(contains(msg, "duplicate")) << msg;
  EXPECT_TRUE(contains(msg, "box")) << msg;
}

TEST_F(BadScene, MissingAssetName) {
  const std::string msg = errorOf("assets:\n  - {mesh: " + kBoxMesh + ", pose: {x: 0, y: 0}}\n");
  EXPECT_TRUE(contains(msg, "assets[0].name")) << msg;
}

TEST_F(BadScene, NonPositiveScale) {
  const std::string msg = errorOf("assets:\n" + asset("    scale: 0\n"));
  EXPECT_TRUE(contains(msg, "assets[0].scale")) << msg;
}

TEST_F(BadScene, BadUpAxis) {
  const std::string msg = errorOf("assets:\n" + asset("    up_axis: x\n"));
  EXPECT_TRUE(contains(msg, "assets[0].up_axis")) << msg;
}

TEST_F(BadScene, ExplicitAbsorptionWins) {
  const Scene s = loadScene(write("water: {absorption_db_per_m: 0.05}\n"));
  EXPECT_DOUBLE_EQ(s.description.water.absorptionDbPerM(720e3, 30.0), 0.05);
  EXPECT_DOUBLE_EQ(s.description.water.absorptionDbPerM(100e3, 5.0), 0.05);
}

TEST_F(BadScene, SoundSpeedOutOfRange) {
  const std::string msg = errorOf("water: {sound_speed_mps: 340}\n");
  EXPECT_TRUE(contains(msg, "water.sound_speed_mps")) << msg;
  EXPECT_TRUE(contains(msg, "340")) << msg;
}

TEST_F(BadScene, PhOutOfRange) {
  const std::string msg = errorOf("water: {ph: 80}\n");
  EXPECT_TRUE(contains(msg, "water.ph")) << msg;
  EXPECT_TRUE(contains(msg, "80")) << msg;
}

TEST_F(BadScene, AbsorptionOutOfRangeNamesTheValue) {
  const std::string msg = errorOf("water: {absorption_db_per_m: 12.5}\n");
  EXPECT_TRUE(contains(msg, "water.absorption_db_per_m")) << msg;
  EXPECT_TRUE(contains(msg, "12.5")) << msg;
}

// Roll and pitch, in the map form and as the last two of six list entries, in degrees.
TEST_F(BadScene, RollAndPitchInBothPoseForms) {
  const Scene s =
      loadScene(write("assets:\n"
                      "  - {name: a, mesh: " +
                      kBoxMesh +
                      ", pose: {x: 1, y: 2, yaw_deg: 30, roll_deg: 5, pitch_deg: -7}}\n"
                      "  - {name: b, mesh: " +
                      kBoxMesh + ", pose: [1, 2, -4, 30, 5, -7]}\n"));
  ASSERT_EQ(s.assets.size(), 2u);
  for (const auto& a : s.assets) {
    EXPECT_NEAR(a.spec.pose.yaw, degToRad(30.0), 1e-12) << a.spec.name;
    EXPECT_NEAR(a.spec.pose.roll, degToRad(5.0), 1e-12) << a.spec.name;
    EXPECT_NEAR(a.spec.pose.pitch, degToRad(-7.0), 1e-12) << a.spec.name;
  }
  // The placed asset turns by yaw about z, then pitch about y, then roll about x (ZYX): its
  // forward axis is (cos p cos y, cos p sin y, -sin p) and its up axis has z = cos r cos p.
  const Eigen::Matrix3d R = s.assets[1].pose().linear();
  const double y = degToRad(30.0), p = degToRad(-7.0), r = degToRad(5.0);
  EXPECT_NEAR(R(0, 0), std::cos(p) * std::cos(y), 1e-12);
  EXPECT_NEAR(R(1, 0), std::cos(p) * std::sin(y), 1e-12);
  EXPECT_NEAR(R(2, 0), -std::sin(p), 1e-12);
  EXPECT_NEAR(R(2, 1), std::sin(r) * std::cos(p), 1e-12);
  EXPECT_NEAR(R(2, 2), std::cos(r) * std::cos(p), 1e-12);
}

TEST(WaterSpec, AbsorptionAt720kHz) {
  WaterSpec w;  // 10 deg C, 35 ppt, pH 8
  ASSERT_DOUBLE_EQ(w.temperature_c, 10.0);
  ASSERT_DOUBLE_EQ(w.salinity_ppt, 35.0);
  const double a = w.absorptionDbPerM(720e3, 30.0);
  EXPECT_GT(a, 0.15);
  EXPECT_LT(a, 0.3);
}

TEST(WaterSpec, AbsorptionIncreasesWithFrequency) {
  WaterSpec w;
  double previous = 0.0;
  for (double f : {1e3, 10e3, 50e3, 100e3, 300e3, 720e3, 900e3, 1.2e6, 2e6}) {
    const double a = w.absorptionDbPerM(f, 30.0);
    EXPECT_GT(a, previous) << f;
    previous = a;
  }
  // Known magnitudes: about 0.03-0.04 dB/m at 100 kHz (10 deg C, 35 ppt).
  EXPECT_GT(w.absorptionDbPerM(100e3, 0.0), 0.025);
  EXPECT_LT(w.absorptionDbPerM(100e3, 0.0), 0.045);
}

TEST(WaterSpec, ExplicitAbsorptionWins) {
  WaterSpec w;
  w.absorption_db_per_m = 0.123;
  EXPECT_DOUBLE_EQ(w.absorptionDbPerM(720e3, 30.0), 0.123);
  EXPECT_DOUBLE_EQ(w.absorptionDbPerM(50e3, 0.0), 0.123);
}

}  // namespace
}  // namespace flsim

namespace flsim {
namespace {

TEST(LoadScene, HeightmapRaisesTheSeabed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("flsim_heightmap_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  cv::Mat hm(3, 4, CV_16UC1, cv::Scalar(0));
  hm.at<uint16_t>(1, 2) = 65535;  // one white pixel: height_m above the plane
  writePng(dir / "hm.png", hm);
  std::ofstream(dir / "s.yaml")
      << "seabed:\n  depth_m: 20\n  heightmap: {file: hm.png, resolution_m: 0.5, height_m: 3, "
         "origin_m: [10, -4]}\n";
  const Scene s = loadScene((dir / "s.yaml").string());
  ASSERT_EQ(s.seabed_relief.vertices.size(), 12u);
  EXPECT_EQ(s.seabed_relief.triangles.size(), 2u * 2u * 3u);
  const auto lo = s.seabed_relief.min(), hi = s.seabed_relief.max();
  EXPECT_NEAR(lo.z(), -20.0, 1e-5);
  EXPECT_NEAR(hi.z(), -17.0, 1e-5);
  EXPECT_NEAR(0.5 * (lo.x() + hi.x()), 10.0, 1e-5);  // centred on origin_m
  EXPECT_NEAR(0.5 * (lo.y() + hi.y()), -4.0, 1e-5);
  EXPECT_NEAR(hi.x() - lo.x(), 1.5, 1e-5);
  // The raised vertex is row 1 (y decreases with rows), column 2.
  const auto& v = s.seabed_relief.vertices[1 * 4 + 2];
  EXPECT_NEAR(v.z(), -17.0, 1e-5);
  EXPECT_NEAR(v.x(), 10.0 - 0.75 + 2 * 0.5, 1e-5);
  EXPECT_NEAR(v.y(), -4.0 + 0.5 - 1 * 0.5, 1e-5);
  // A ray straight down onto the raised vertex stops 3 m above the plane.
  const RayScene rays(s);
  EXPECT_NEAR(rays.clearance(Vector3(v.x(), v.y(), -10.0), 20.0), 7.0, 1e-4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace flsim
