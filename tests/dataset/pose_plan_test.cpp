// Pose planning: the grid covers the annulus, views face the asset, splits come from a stable
// hash, and poses whose vehicle sphere meets real geometry are discarded and counted.
#include "flsim/dataset/pose_plan.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <tuple>

#include "dataset_test_util.h"
#include "flsim/sonar/projection.h"

namespace flsim {
namespace {

using test::kDepth;

TEST(CollisionChecker, ReportsEachReasonAtKnownPoints) {
  const Scene scene = test::tinyScene(false, 0.0);  // box 4 x 1.5 x 1.5 m at the origin
  const RayScene rays(scene);
  const CollisionChecker c(scene, rays);
  EXPECT_NEAR(c.seabedHeight(5.0, 5.0), -kDepth, 1e-4);
  EXPECT_NEAR(c.seabedHeight(0.0, 0.0), -kDepth, 1e-4);  // under the box: stepped over
  EXPECT_EQ(c.check({20, 0, -kDepth - 0.2}, 1.0), DiscardReason::kBelowSeabed);
  EXPECT_TRUE(c.insideMesh({0.5, 0.2, -kDepth + 0.7}));
  EXPECT_FALSE(c.insideMesh({0.0, 3.0, -kDepth + 0.7}));
  EXPECT_FALSE(c.insideMesh({0.0, 0.0, -kDepth + 3.0}));
  EXPECT_EQ(c.check({0.5, 0.2, -kDepth + 0.7}, 0.0), DiscardReason::kInsideMesh);
  EXPECT_EQ(c.check({20, 0, -kDepth + 0.6}, 1.0), DiscardReason::kNearSeabed);
  // 0.6 m beside the box's +y face: 0.75 m above the seabed the seabed is nearer than 0.8 m;
  // 1.4 m above it only the face is within 0.7 m.
  EXPECT_EQ(c.check({0.0, 0.75 + 0.6, -kDepth + 0.75}, 0.8), DiscardReason::kNearSeabed);
  EXPECT_EQ(c.check({0.0, 0.75 + 0.6, -kDepth + 1.4}, 0.7), DiscardReason::kNearMesh);
  EXPECT_FALSE(c.check({0.0, 0.75 + 0.8, -kDepth + 1.4}, 0.7).has_value());
  // Above the top face: 1.0 m clear of it.
  EXPECT_EQ(c.check({1.0, 0.0, -kDepth + 2.5}, 1.1), DiscardReason::kNearMesh);
  EXPECT_FALSE(c.check({1.0, 0.0, -kDepth + 2.5}, 0.9).has_value());
}

TEST(PosePlan, GridCoversTheAnnulusAtEveryAltitudeAndView) {
  const Scene scene = test::tinyScene();
  const RayScene rays(scene);
  const SonarConfig sonar = test::tinySonar();
  DatasetConfig cfg = test::tinyConfig();
  cfg.grid.altitudes_m = {3.0, 4.5};
  cfg.grid.vehicle_radius_m = 0.0;
  cfg.none.ratio = 0.0;
  const PosePlan plan = planPoses(scene, rays, sonar, cfg);

  // Expected grid points: offsets (i + 1/2, j) with 5 <= 4 |(i + 1/2, j)| <= 13, per asset.
  long expected_points = 0;
  for (int i = -4; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const double d = 4.0 * std::hypot(i + 0.5, j);
      expected_points += d >= 5.0 && d <= 13.0;
    }
  EXPECT_EQ(plan.grid_points, 2 * expected_points);
  ASSERT_EQ(long(plan.poses.size()), 2 * expected_points * 2 * 2);

  for (const DatasetPose& p : plan.poses) {
    ASSERT_EQ(p.kind, PoseKind::kObject);
    const AssetModel& a = scene.assets[size_t(p.asset)];
    const double dx = a.spec.pose.x - p.vehicle.x, dy = a.spec.pose.y - p.vehicle.y;
    const double d = std::hypot(dx, dy);
    EXPECT_GE(d, 5.0 - 1e-9) << p.name;
    EXPECT_LE(d, 13.0 + 1e-9) << p.name;
    EXPECT_NEAR(d, 4.0 * std::hypot(p.grid_i + 0.5, p.grid_j), 1e-9) << p.name;
    EXPECT_NEAR(p.vehicle.z, -kDepth + cfg.grid.altitudes_m[size_t(p.altitude_index)], 1e-4);
    // View 0 faces the asset origin; view 1 is turned by +15 deg.
    const double facing = std::atan2(dy, dx) + cfg.grid.view_offsets_rad[size_t(p.view_index)];
    EXPECT_NEAR(wrapAngle(p.vehicle.yaw - facing), 0.0, 1e-9) << p.name;
    EXPECT_EQ(p.vehicle.pitch, 0.0);
  }
  // No sonar lies on a place-region boundary (the asset frame's diagonals), where rounding would
  // pick its class: on the plain grid (offsets (i, j)) the points with |i| = |j| did, a third of
  // this grid's. Here the nearest is 6 degrees off.
  double margin = kPi;
  for (const DatasetPose& p : plan.poses) {
    const Isometry3 X_MS = p.vehicle.toIsometry() * sonar.mountPose();
    const Vector3 p_A = scene.assets[size_t(p.asset)].pose().inverse() * X_MS.translation();
    const double theta = std::atan2(p_A.y(), p_A.x());
    margin = std::min(margin, std::abs(std::remainder(theta - kPi / 4, kPi / 2)));
  }
  EXPECT_GT(margin, degToRad(3.0));
  // Names are unique and stable.
  std::map<std::string, int> names;
  for (const auto& p : plan.poses) ++names[p.name];
  EXPECT_EQ(names.size(), plan.poses.size());
  EXPECT_EQ(names.count("box_g0000_a0_v0"), 1u);
  EXPECT_EQ(names.count("drum_g0000_a1_v1"), 1u);
}

TEST(PosePlan, SplitsComeFromTheGridPointNotTheRunOrder) {
  const Scene scene = test::tinyScene();
  const RayScene rays(scene);
  const SonarConfig sonar = test::tinySonar();
  DatasetConfig both = test::tinyConfig();
  both.grid.spacing_m = 1.0;  // many grid points, for the share check
  both.none.ratio = 0.0;
  DatasetConfig drum_only = both;
  drum_only.assets = {"drum"};
  const PosePlan a = planPoses(scene, rays, sonar, both);
  const PosePlan b = planPoses(scene, rays, sonar, drum_only);
  std::map<std::string, const DatasetPose*> by_name;
  for (const auto& p : a.poses) by_name[p.name] = &p;
  ASSERT_GT(b.poses.size(), 100u);
  for (const auto& p : b.poses) {
    ASSERT_TRUE(by_name.count(p.name)) << p.name;
    EXPECT_EQ(by_name[p.name]->split, p.split) << p.name;
    EXPECT_EQ(by_name[p.name]->vehicle.x, p.vehicle.x);
  }
  // All views and altitudes of a grid point share its split (they are near-duplicates).
  std::map<std::pair<int, int>, Split> point_split;
  std::array<long, 3> count{};
  for (const auto& p : a.poses) {
    const auto key = std::make_pair(p.asset, p.grid_index);
    if (point_split.count(key))
      EXPECT_EQ(point_split[key], p.split) << p.name;
    else
      point_split[key] = p.split, ++count[size_t(p.split)];
  }
  const double n = double(point_split.size());
  EXPECT_GT(n, 600.0);
  EXPECT_NEAR(count[0] / n, 0.8, 0.05);
  EXPECT_NEAR(count[1] / n, 0.1, 0.03);
  EXPECT_NEAR(count[2] / n, 0.1, 0.03);
  EXPECT_EQ(a.object_poses[0] + a.object_poses[1] + a.object_poses[2], long(a.poses.size()));
}

// With split blocks, every grid point of a block (a square of block_m in the asset frame) has
// the block's split, so neighbouring views do not straddle train and val; the blocks still
// spread over the splits.
TEST(PosePlan, SplitBlocksKeepNeighbouringPointsTogether) {
  const Scene scene = test::tinyScene();
  const RayScene rays(scene);
  const SonarConfig sonar = test::tinySonar();
  DatasetConfig cfg = test::tinyConfig();
  cfg.grid.spacing_m = 1.0;
  cfg.none.ratio = 0.0;
  cfg.splits.block_m = 4.0;
  const PosePlan plan = planPoses(scene, rays, sonar, cfg);
  std::map<std::tuple<int, long, long>, Split> block_split;
  std::array<long, 3> points{};
  long neighbours = 0, straddling = 0;
  std::map<std::tuple<int, int, int>, Split> at;  // (asset, i, j) -> split
  for (const DatasetPose& p : plan.poses) {
    const auto key = std::make_tuple(p.asset, long(std::floor((p.grid_i + 0.5) * 1.0 / 4.0)),
                                     long(std::floor(p.grid_j * 1.0 / 4.0)));
    if (block_split.count(key))
      EXPECT_EQ(block_split[key], p.split) << p.name;
    else
      block_split[key] = p.split;
    if (!at.count({p.asset, p.grid_i, p.grid_j})) ++points[size_t(p.split)];
    at[{p.asset, p.grid_i, p.grid_j}] = p.split;
  }
  // Grid neighbours 1 m apart in different splits: only across block edges, a quarter of the
  // pairs at most (a block is 4 x 4 points); split per grid point, a third of them would.
  for (const auto& [k, split] : at) {
    const auto right = at.find({std::get<0>(k), std::get<1>(k) + 1, std::get<2>(k)});
    if (right == at.end()) continue;
    ++neighbours;
    straddling += right->second != split;
  }
  EXPECT_GT(neighbours, 200);
  EXPECT_LT(straddling, neighbours / 4);
  EXPECT_GT(block_split.size(), 30u);
  for (long n : points) EXPECT_GT(n, 0);
}

TEST(PosePlan, DiscardsPosesThatCollideWithRealGeometry) {
  const Scene scene = test::tinyScene(false, 0.0);
  const RayScene rays(scene);
  const SonarConfig sonar = test::tinySonar();
  DatasetConfig cfg = test::tinyConfig();
  cfg.grid.spacing_m = 0.5;
  cfg.grid.min_distance_m = 0.0;
  cfg.grid.max_distance_m = 4.0;
  cfg.grid.altitudes_m = {0.5, 2.0};
  cfg.grid.view_offsets_rad = {0.0};
  cfg.grid.vehicle_radius_m = 0.6;
  cfg.none.ratio = 0.0;
  const PosePlan plan = planPoses(scene, rays, sonar, cfg);
  const CollisionChecker checker(scene, rays);
  // At 0.5 m altitude every pose is within 0.6 m of the seabed or inside the 1.5 m tall box...
  for (const auto& p : plan.poses) EXPECT_EQ(p.altitude_index, 1) << p.name;
  EXPECT_GT(plan.discarded_object[size_t(DiscardReason::kInsideMesh)], 10);
  EXPECT_GT(plan.discarded_object[size_t(DiscardReason::kNearSeabed)], 100);
  // ... and at 2.0 m those above or beside the box (its top is at 1.5 m) are too close to it.
  EXPECT_GT(plan.discarded_object[size_t(DiscardReason::kNearMesh)], 10);
  EXPECT_EQ(plan.discarded_object[size_t(DiscardReason::kBelowSeabed)], 0);
  long discarded = 0;
  for (long d : plan.discarded_object) discarded += d;
  EXPECT_EQ(discarded + long(plan.poses.size()), plan.grid_points * 2);
  // No kept pose is within the radius of the box (analytic distance to the axis-aligned box)
  // or the seabed; and every discarded grid point at 2 m was.
  long near_box = 0;
  for (int i = -9; i <= 8; ++i)
    for (int j = -8; j <= 8; ++j) {
      const double x = 0.5 * (i + 0.5), y = 0.5 * j;
      if (std::hypot(x, y) > 4.0 + 1e-9) continue;
      const Vector3 out(std::max(std::abs(x) - 2.0, 0.0), std::max(std::abs(y) - 0.75, 0.0), 0.5);
      near_box += out.norm() < 0.6;
    }
  EXPECT_EQ(plan.discarded_object[size_t(DiscardReason::kNearMesh)], near_box);
  for (const auto& p : plan.poses) {
    const Vector3 out(std::max(std::abs(p.vehicle.x) - 2.0, 0.0), std::max(std::abs(p.vehicle.y) - 0.75, 0.0),
                      std::max(p.vehicle.z - (-kDepth + 1.5), 0.0));
    EXPECT_GE(out.norm(), 0.6 - 1e-4) << p.name;
    EXPECT_GE(p.vehicle.z + kDepth, 0.6);
  }
}

TEST(PosePlan, JitterStaysInItsBoundsAndBelowSeabedIsDiscarded) {
  const Scene scene = test::tinyScene();
  const RayScene rays(scene);
  const SonarConfig sonar = test::tinySonar();
  DatasetConfig cfg = test::tinyConfig();
  cfg.grid.altitudes_m = {0.3};
  cfg.grid.vehicle_radius_m = 0.0;
  cfg.jitter.position_m = 0.5;
  cfg.jitter.yaw_rad = degToRad(5.0);
  cfg.jitter.altitude_m = 0.6;  // some poses end up below the seabed
  cfg.jitter.tilt_rad = degToRad(3.0);
  cfg.none.ratio = 0.0;
  const PosePlan plan = planPoses(scene, rays, sonar, cfg);
  EXPECT_GT(plan.discarded_object[size_t(DiscardReason::kBelowSeabed)], 5);
  double max_tilt = 0.0;
  for (const auto& p : plan.poses) {
    const double h = p.vehicle.z + kDepth;
    EXPECT_GE(h, 0.0);
    EXPECT_LE(h, 0.9 + 1e-9);
    EXPECT_LE(std::abs(p.vehicle.pitch), degToRad(3.0) + 1e-12);
    max_tilt = std::max(max_tilt, std::abs(p.vehicle.pitch));
    const AssetModel& a = scene.assets[size_t(p.asset)];
    const double d = std::hypot(a.spec.pose.x - p.vehicle.x, a.spec.pose.y - p.vehicle.y);
    EXPECT_NEAR(d, 4.0 * std::hypot(p.grid_i + 0.5, p.grid_j), 0.5 * std::sqrt(2.0) + 1e-9);
  }
  EXPECT_GT(max_tilt, degToRad(2.0));
  // Same config and seed: same plan; another seed: other jitter.
  const PosePlan again = planPoses(scene, rays, sonar, cfg);
  ASSERT_EQ(again.poses.size(), plan.poses.size());
  for (size_t i = 0; i < plan.poses.size(); ++i) EXPECT_EQ(again.poses[i].vehicle.x, plan.poses[i].vehicle.x);
  cfg.seed += 1;
  const PosePlan other = planPoses(scene, rays, sonar, cfg);
  EXPECT_NE(other.poses[0].vehicle.x, plan.poses[0].vehicle.x);
}

TEST(PosePlan, NonePosesFillTheirQuotasAndFaceAwayFromAssets) {
  const Scene scene = test::tinyScene();
  const RayScene rays(scene);
  const SonarConfig sonar = test::tinySonar();
  DatasetConfig cfg = test::tinyConfig();
  cfg.none.per_split = std::array<long, 3>{12, 4, 3};
  const PosePlan plan = planPoses(scene, rays, sonar, cfg);
  std::array<long, 3> n{};
  for (const auto& p : plan.poses) {
    if (p.kind != PoseKind::kNone) continue;
    ++n[size_t(p.split)];
    const Isometry3 X_MS = p.vehicle.toIsometry() * sonar.mountPose();
    for (const auto& a : scene.assets) {
      const Obb o = projectObb(X_MS, a.pose(), a.footprint_m, ProjectionModel(sonar));
      EXPECT_FALSE(o.in_view) << p.name << " sees " << a.spec.name;
    }
  }
  EXPECT_EQ(n, (std::array<long, 3>{12, 4, 3}));
  EXPECT_EQ(plan.none_planned, n);
  EXPECT_GT(plan.none_rejected_visible, 0);
  // Ratio mode: round(ratio x object poses) per split.
  cfg.none.per_split.reset();
  cfg.none.ratio = 0.5;
  const PosePlan r = planPoses(scene, rays, sonar, cfg);
  for (int s = 0; s < 3; ++s) EXPECT_EQ(r.none_planned[size_t(s)], std::llround(0.5 * r.object_poses[size_t(s)]));
}

TEST(PosePlan, SplitOfHashAvoidsEmptySplits) {
  SplitSpec s;
  s.share = {0.5, 0.5, 0.0};
  for (uint64_t h = 0; h < 2000; ++h) EXPECT_NE(splitOfHash(h, s), Split::kTest);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);  // the published FNV-1a test vector
}

}  // namespace
}  // namespace flsim
