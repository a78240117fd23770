#pragma once
// Configuration of `flsim dataset`: which poses to render around which assets, how to label
// them and what to write. Plain structs with a default and a unit on every field; read from
// YAML in one place (parseDatasetConfig) and validated with errors naming the key.
#include <yaml-cpp/yaml.h>

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/scene/scene.h"
#include "flsim/sonar/sonar_config.h"
#include "flsim/util/image_io.h"

namespace flsim {

/// The dataset splits, in the order they appear everywhere (folders, counts, manifest).
enum class Split { kTrain = 0, kVal = 1, kTest = 2 };
constexpr int kNumSplits = 3;
/// "train", "val" or "test".
const char* splitName(Split s);

/// Which oriented box goes into the YOLO label files.
enum class ObbSource { kPose, kPixels };
/// "pose" or "pixels".
const char* obbSourceName(ObbSource s);
/// Parses "pose" / "pixels"; throws Error naming `where` otherwise.
ObbSource parseObbSource(const std::string& text, const std::string& where);

/// The pose grid laid around each selected asset (paper Sec. III-C): a square grid of
/// `spacing_m` in the asset frame, kept where the horizontal distance from the asset origin lies
/// in [min_distance_m, max_distance_m]; every grid point is rendered at every altitude and with
/// every view offset (the sonar facing the asset origin, turned by the offset).
struct GridSpec {
  double spacing_m{2.0};                      // [m] > 0
  double min_distance_m{4.0};                 // [m] >= 0
  std::optional<double> max_distance_m;       // [m]; unset = 0.9 * sonar max range
  std::vector<double> altitudes_m{2.5, 4.0};  // [m] vehicle height above the local seabed, > 0
  std::vector<double> view_offsets_rad{0.0, degToRad(-15.0), degToRad(15.0)};  // [rad] |.| < pi
  double vehicle_radius_m{1.0};  // [m] collision sphere around the vehicle origin, >= 0

  /// The annulus' outer radius [m] for a sonar of `max_range_m`.
  double maxDistance(double max_range_m) const { return max_distance_m ? *max_distance_m : 0.9 * max_range_m; }
};

/// Uniform jitter added to every object pose, drawn from a counter-based hash of (seed, pose
/// id), so it does not depend on the run order. Zero = none.
struct JitterSpec {
  double position_m{0.0};  // [m] half width, applied to x and y
  double yaw_rad{0.0};     // [rad] half width
  double altitude_m{0.0};  // [m] half width
  double tilt_rad{0.0};    // [rad] half width of the vehicle pitch (positive nose down)
};

/// How many `none` images (poses that see no asset) to add per split: `ratio` times the number
/// of planned object poses of that split, or exact counts.
struct NoneSpec {
  double ratio{0.1};                                      // [-] >= 0
  std::optional<std::array<long, kNumSplits>> per_split;  // train, val, test; overrides ratio
};

/// Split shares; they must sum to 1.
struct SplitSpec {
  std::array<double, kNumSplits> share{0.8, 0.1, 0.1};  // [-] train, val, test
  // [m] > 0: grid points split by squares of this side in the asset frame, so neighbouring
  // points (near-duplicate views) share a split too; 0: each grid point on its own.
  double block_m{0.0};
};

struct LabelSpec {
  ObbSource obb_source{ObbSource::kPose};
  long min_visible_pixels{30};       // [px] echo pixels for an asset to count as visible, >= 1
  double min_visible_fraction{0.3};  // [-] share of the box area left after clipping, in (0, 1]
  bool keep_empty_views{false};      // keep object poses that see no asset (as `none` images)
};

struct OutputSpec {
  int previews{0};   // preview images with the labels drawn, >= 0
  bool dota{false};  // also write DOTA labels
  PngOptions png;    // zlib level 1 + Z_RLE: see docs/dataset.md for the measurement
};

/// The whole dataset configuration.
struct DatasetConfig {
  std::string source;               // the YAML file it came from (for messages), may be empty
  std::string scene_path;           // scene YAML (resolved against the config file's folder)
  std::string sonar_path;           // sonar YAML; empty = Gemini 720i defaults
  std::vector<std::string> assets;  // asset names to lay grids around; empty = all
  uint64_t seed{1};
  GridSpec grid;
  JitterSpec jitter;
  NoneSpec none;
  SplitSpec splits;
  LabelSpec labels;
  OutputSpec output;

  /// Throws Error("<where>.<field>: ...") for the first impossible value.
  void validate(const std::string& where = "dataset") const;
  /// Checks the asset names against the scene and the distances against the sonar.
  void validateAgainst(const Scene& scene, const SonarConfig& sonar, const std::string& where = "dataset") const;
  /// Indices of the selected assets in scene order.
  std::vector<size_t> selectedAssets(const Scene& scene) const;
  /// Canonical JSON of every field (defaults resolved against `sonar`), as in manifest.json.
  nlohmann::json toJson(const SonarConfig& sonar) const;
};

/// Reads a dataset mapping over the defaults and validates it. `where` prefixes errors;
/// `base_dir` resolves relative scene and sonar paths.
DatasetConfig parseDatasetConfig(const YAML::Node& node, const std::string& where, const std::string& base_dir);
/// Reads a dataset YAML file.
DatasetConfig loadDatasetConfig(const std::string& path);

}  // namespace flsim
