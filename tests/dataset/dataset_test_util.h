#pragma once
// Tiny scenes, sonars and configs for the dataset tests, and a byte-for-byte directory compare.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "../support/read_file.h"
#include "flsim/dataset/dataset_config.h"
#include "flsim/scene/scene.h"
#include "flsim/sonar/sonar_config.h"

namespace flsim::test {

namespace fs = std::filesystem;

constexpr double kDepth = 10.0;  // [m] seabed at z = -10

/// Flat seabed at -10 m with a 4 x 1.5 x 1.5 m box "box" (class "box") at (0, 0) and, when
/// `two`, a 1 m radius, 2 m tall cylinder "drum" (class "drum") at (30, 0).
inline Scene tinyScene(bool two = true, double box_yaw_deg = 30.0) {
  Scene s;
  s.description.seabed.depth_m = kDepth;
  s.description.seabed.roughness = 0.05;
  AssetSpec box;
  box.name = "box";
  box.class_name = "box";
  box.pose.z = -kDepth;
  box.pose.yaw = degToRad(box_yaw_deg);
  addAsset(s, box, makeBoxMesh(4.0, 1.5, 1.5), Material{0.9, 0.2, 0.3});
  if (two) {
    AssetSpec drum;
    drum.name = "drum";
    drum.class_name = "drum";
    drum.pose.x = 30.0;
    drum.pose.z = -kDepth;
    addAsset(s, drum, makeCylinderMesh(1.0, 2.0, 16), Material{0.8, 0.2, 0.3});
  }
  return s;
}

/// A small, fast sonar: 64 beams x 16 elevation rays, 110 x 128 fan (the default geometry).
inline SonarConfig tinySonar() {
  SonarConfig c;
  c.num_beams = 64;
  c.elevation_rays = 16;
  c.image_width_px = 110;
  c.image_height_px = 128;
  c.range_resolution_m = c.max_range_m / 128.0;
  c.imaging.sidelobe_beams = 6;
  return c;
}

/// A grid of a few dozen poses per asset.
inline DatasetConfig tinyConfig() {
  DatasetConfig c;
  c.scene_path = "in-memory";
  c.seed = 7;
  c.grid.spacing_m = 4.0;
  c.grid.min_distance_m = 5.0;
  c.grid.max_distance_m = 13.0;
  c.grid.altitudes_m = {3.0};
  c.grid.view_offsets_rad = {0.0, degToRad(15.0)};
  c.none.ratio = 0.2;
  c.labels.min_visible_pixels = 5;
  c.output.previews = 3;
  c.output.dota = true;
  return c;
}

/// A fresh directory under the test temp dir, named after the running test.
inline fs::path testDir(const std::string& suffix = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(::testing::TempDir()) / ("flsim_ds_" + std::to_string(::getpid()) + "_" +
                                                       info->test_suite_name() + "_" + info->name() + suffix);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using flsim::testing::readFile;

/// Every entry under `root` (relative path -> file bytes, or "<dir>" for directories).
inline std::map<std::string, std::string> treeOf(const fs::path& root) {
  std::map<std::string, std::string> t;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string rel = fs::relative(it->path(), root).string();
    t[rel] = it->is_directory() ? std::string("<dir>") : readFile(it->path());
  }
  return t;
}

/// Expects two directory trees to hold the same entries with the same bytes.
inline void expectSameTree(const fs::path& a, const fs::path& b) {
  const auto ta = treeOf(a), tb = treeOf(b);
  ASSERT_GT(ta.size(), 10u);
  for (const auto& [k, v] : ta) {
    auto it = tb.find(k);
    if (it == tb.end()) {
      ADD_FAILURE() << k << " only in " << a;
      continue;
    }
    EXPECT_TRUE(v == it->second) << k << " differs (" << v.size() << " vs " << it->second.size() << " bytes)";
  }
  for (const auto& [k, v] : tb)
    if (!ta.count(k)) ADD_FAILURE() << k << " only in " << b;
}

}  // namespace flsim::test
