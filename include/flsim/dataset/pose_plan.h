#pragma once
// The poses a dataset renders: grids around the selected assets (paper Sec. III-C, Fig. 3) and
// `none` poses that see no asset, each checked for collisions against the real geometry and
// given a split by a stable hash. The plan is a pure function of (scene, sonar, config), so
// every shard and every resumed run computes the same one.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flsim/dataset/dataset_config.h"
#include "flsim/scene/ray_scene.h"
#include "flsim/util/hash.h"  // fnv1a64

namespace flsim {

/// Why a candidate pose was not rendered.
enum class DiscardReason { kBelowSeabed = 0, kInsideMesh = 1, kNearSeabed = 2, kNearMesh = 3 };
constexpr int kNumDiscardReasons = 4;
/// "below_seabed", "inside_mesh", "near_seabed", "near_mesh".
const char* discardReasonName(DiscardReason r);

/// Collision checks of the vehicle sphere against the scene's triangles (Embree point and ray
/// queries; no bounding boxes). Immutable; safe to call from many threads.
class CollisionChecker {
 public:
  /// `rays` must be built from `scene` and outlive the checker.
  CollisionChecker(const Scene& scene, const RayScene& rays);

  /// z [m] of the seabed surface (relief or plane) below or above map (x, y).
  double seabedHeight(double x, double y) const;
  /// True when `p_M` lies inside a closed asset part (the first surface a ray from p meets is
  /// seen from its inside, for any of three directions).
  bool insideMesh(const Vector3& p_M) const;
  /// The first reason the sphere of `radius_m` around `p_M` is not free, checked in the order
  /// below_seabed, inside_mesh, near_seabed (height above the local seabed < radius), near_mesh
  /// (any surface closer than the radius); nothing when the sphere is free.
  std::optional<DiscardReason> check(const Vector3& p_M, double radius_m) const;

 private:
  const Scene& scene_;
  const RayScene& rays_;
  double top_z_{0.0};  // [m] above every surface of the scene
};

enum class PoseKind { kObject, kNone };

/// One planned image.
struct DatasetPose {
  std::string name;  // file stem: <asset>_g<grid>_a<altitude>_v<view> or none_c<candidate>
  uint64_t id{0};    // fnv1a64(name): keys the render seed, jitter, shard and preview choice
  PoseKind kind{PoseKind::kObject};
  int asset{-1};             // scene index of the asset the grid is laid around (-1: none pose)
  int grid_index{-1};        // index among the asset's kept grid points (none: candidate index)
  int grid_i{0}, grid_j{0};  // grid indices: the offset is (grid_i + 1/2, grid_j) spacings along the asset's x, y
  int altitude_index{0};
  int view_index{0};
  double altitude_m{0.0};  // [m] nominal altitude above the local seabed
  Pose3 vehicle;           // X_MB, jitter included
  Split split{Split::kTrain};
};

/// The planned poses (in plan order: assets in scene order, grid points, altitudes, views, then
/// none poses) and what planning discarded.
struct PosePlan {
  std::vector<DatasetPose> poses;
  long grid_points{0};                                      // kept grid points over all selected assets
  std::array<long, kNumDiscardReasons> discarded_object{};  // object poses discarded per reason
  std::array<long, kNumDiscardReasons> discarded_none{};    // none candidates discarded per reason
  std::array<long, kNumSplits> object_poses{};              // planned object poses per split
  std::array<long, kNumSplits> none_requested{};            // none poses wanted per split
  std::array<long, kNumSplits> none_planned{};              // none poses found per split
  long none_candidates{0};                                  // candidates drawn
  long none_rejected_visible{0};                            // candidates whose fan could contain an asset
};

/// The split of a hash: uniform u in (0, 1) against the cumulative split shares.
Split splitOfHash(uint64_t hash, const SplitSpec& splits);
/// The render seed of a pose: hash of (dataset seed, pose id).
uint64_t renderSeed(uint64_t seed, uint64_t pose_id);

/// Plans every pose of the dataset. `sonar` gives the mount, range and field of view.
PosePlan planPoses(const Scene& scene, const RayScene& rays, const SonarConfig& sonar, const DatasetConfig& config);

}  // namespace flsim
