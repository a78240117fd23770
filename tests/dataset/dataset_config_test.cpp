// Dataset configuration: every key is read over the defaults, and bad input is rejected with an
// error naming the file and key.
#include "flsim/dataset/dataset_config.h"

#include <gtest/gtest.h>

#include "dataset_test_util.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

DatasetConfig parse(const std::string& yaml) {
  return parseDatasetConfig(YAML::Load(yaml), "cfg.yaml:", "/base");
}

std::string errorOf(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DatasetConfig, ReadsEveryKeyOverTheDefaults) {
  const DatasetConfig c = parse(R"(
scene: plant.yaml
sonar: /abs/sonar.yaml
assets: [manifold, plet]
seed: 42
grid: {spacing_m: 1.5, min_distance_m: 3, max_distance_m: 12, altitudes_m: [2, 3, 5], view_offsets_deg: [0, 10],
       vehicle_radius_m: 0.8}
jitter: {position_m: 0.3, yaw_deg: 4, altitude_m: 0.1, tilt_deg: 1}
none: {train: 10, val: 2, test: 3}
splits: {train: 0.7, val: 0.2, test: 0.1, block_m: 6}
labels: {obb_source: pixels, min_visible_pixels: 12, min_visible_fraction: 0.5, keep_empty_views: true}
output: {previews: 4, dota: true, png_level: 3, png_rle: false}
)");
  EXPECT_EQ(c.scene_path, "/base/plant.yaml");
  EXPECT_EQ(c.sonar_path, "/abs/sonar.yaml");
  ASSERT_EQ(c.assets.size(), 2u);
  EXPECT_EQ(c.assets[1], "plet");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_DOUBLE_EQ(c.grid.spacing_m, 1.5);
  EXPECT_DOUBLE_EQ(c.grid.min_distance_m, 3.0);
  EXPECT_DOUBLE_EQ(c.grid.maxDistance(20.0), 12.0);
  EXPECT_EQ(c.grid.altitudes_m.size(), 3u);
  ASSERT_EQ(c.grid.view_offsets_rad.size(), 2u);
  EXPECT_NEAR(c.grid.view_offsets_rad[1], degToRad(10.0), 1e-12);
  EXPECT_DOUBLE_EQ(c.grid.vehicle_radius_m, 0.8);
  EXPECT_NEAR(c.jitter.yaw_rad, degToRad(4.0), 1e-12);
  EXPECT_NEAR(c.jitter.tilt_rad, degToRad(1.0), 1e-12);
  ASSERT_TRUE(c.none.per_split.has_value());
  EXPECT_EQ((*c.none.per_split)[2], 3);
  EXPECT_DOUBLE_EQ(c.splits.share[1], 0.2);
  EXPECT_DOUBLE_EQ(c.splits.block_m, 6.0);
  EXPECT_EQ(c.labels.obb_source, ObbSource::kPixels);
  EXPECT_EQ(c.labels.min_visible_pixels, 12);
  EXPECT_TRUE(c.labels.keep_empty_views);
  EXPECT_EQ(c.output.previews, 4);
  EXPECT_TRUE(c.output.dota);
  EXPECT_EQ(c.output.png.compression_level, 3);
  EXPECT_FALSE(c.output.png.fast_strategy);
}

TEST(DatasetConfig, DefaultsFollowTheSonar) {
  const DatasetConfig c = parse("scene: s.yaml\n");
  EXPECT_DOUBLE_EQ(c.grid.maxDistance(20.0), 18.0);  // 0.9 R_max
  EXPECT_EQ(c.grid.view_offsets_rad.size(), 3u);     // centre and +-15 deg
  EXPECT_EQ(c.labels.obb_source, ObbSource::kPose);
  const auto j = c.toJson(SonarConfig{});
  EXPECT_DOUBLE_EQ(j["grid"]["max_distance_m"].get<double>(), 18.0);
  EXPECT_EQ(j["labels"]["obb_source"], "pose");
  EXPECT_DOUBLE_EQ(j["grid"]["view_offsets_deg"][2].get<double>(), 15.0);
}

TEST(DatasetConfig, RejectsUnknownKeysNamingThem) {
  EXPECT_NE(errorOf("scene: s.yaml\ngrid: {spacing: 2}\n").find("cfg.yaml: grid.spacing: unknown key"),
            std::string::npos)
      << errorOf("scene: s.yaml\ngrid: {spacing: 2}\n");
  EXPECT_NE(errorOf("scene: s.yaml\nsplit: {train: 1}\n").find("split: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("grid: {spacing_m: 2}\n").find("scene: required key is missing"), std::string::npos);
}

TEST(DatasetConfig, RejectsImpossibleValuesNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grid: {spacing_m: 0}", "grid.spacing_m"},
      {"grid: {spacing_m: .nan}", "grid.spacing_m"},
      {"grid: {min_distance_m: -1}", "grid.min_distance_m"},
      {"grid: {min_distance_m: 10, max_distance_m: 5}", "grid.max_distance_m"},
      {"grid: {altitudes_m: [2, 0]}", "grid.altitudes_m[1]"},
      {"grid: {altitudes_m: []}", "grid.altitudes_m"},
      {"grid: {view_offsets_deg: [0, 200]}", "grid.view_offsets_deg[1]"},
      {"grid: {vehicle_radius_m: -0.5}", "grid.vehicle_radius_m"},
      {"grid: {spacing_m: 0.001, max_distance_m: 18}", "grid"},
      {"jitter: {yaw_deg: -1}", "jitter.yaw_deg"},
      {"jitter: {tilt_deg: 95}", "jitter.tilt_deg"},
      {"none: {ratio: -0.1}", "none.ratio"},
      {"none: {ratio: 0.1, train: 3}", "none"},
      {"none: {val: 2.5}", "none.val"},
      {"splits: {train: 0.8, val: 0.3, test: 0.1}", "splits"},
      {"splits: {train: 0, val: 0.5, test: 0.5}", "splits.train"},
      {"splits: {block_m: -2}", "splits.block_m"},
      {"labels: {obb_source: corners}", "labels.obb_source"},
      {"labels: {min_visible_pixels: 0}", "labels.min_visible_pixels"},
      {"labels: {min_visible_fraction: 0}", "labels.min_visible_fraction"},
      {"labels: {min_visible_fraction: 1.5}", "labels.min_visible_fraction"},
      {"output: {png_level: 12}", "output.png_level"},
      {"seed: -3", "seed"},
      {"assets: manifold", "assets"},
      {"assets: []", "assets"},                                // (was: every asset)
      {"grid: {altitudes_m: [3, 3]}", "grid.altitudes_m[1]"},  // (was: each pose twice)
      {"grid: {view_offsets_deg: [0, 0]}", "grid.view_offsets_deg[1]"},
      {"grid: {altitudes_m: [1e6]}", "grid.altitudes_m[0]"},
  };
  for (const auto& [yaml, key] : cases) {
    const std::string e = errorOf("scene: s.yaml\n" + yaml + "\n");
    EXPECT_NE(e.find("cfg.yaml"), std::string::npos) << yaml << " -> " << e;
    EXPECT_NE(e.find(key), std::string::npos) << yaml << " -> '" << e << "' does not name " << key;
  }
}

TEST(DatasetConfig, ChecksAssetNamesAgainstTheScene) {
  const Scene scene = test::tinyScene();
  DatasetConfig c = test::tinyConfig();
  c.assets = {"box", "crate"};
  try {
    c.validateAgainst(scene, SonarConfig{}, "cfg.yaml");
    FAIL() << "unknown asset accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("assets[1]"), std::string::npos) << what;
    EXPECT_NE(what.find("crate"), std::string::npos) << what;
    EXPECT_NE(what.find("box, drum"), std::string::npos) << what;
  }
  c.assets = {"drum"};
  EXPECT_EQ(c.selectedAssets(scene), std::vector<size_t>{1});
  c.assets = {"drum", "drum"};
  EXPECT_THROW(c.validateAgainst(scene, SonarConfig{}), Error);
  // The annulus must fit: min distance beyond the default 0.9 R_max.
  c = test::tinyConfig();
  c.grid.max_distance_m.reset();
  c.grid.min_distance_m = 19.0;
  EXPECT_THROW(c.validateAgainst(scene, SonarConfig{}), Error);
}

}  // namespace
}  // namespace flsim
