#include "flsim/dataset/pose_plan.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "flsim/util/hash.h"

namespace flsim {

const char* discardReasonName(DiscardReason r) {
  switch (r) {
    case DiscardReason::kBelowSeabed:
      return "below_seabed";
    case DiscardReason::kInsideMesh:
      return "inside_mesh";
    case DiscardReason::kNearSeabed:
      return "near_seabed";
    case DiscardReason::kNearMesh:
      return "near_mesh";
  }
  return "?";
}

Split splitOfHash(uint64_t hash, const SplitSpec& splits) {
  // 53 bits give a uniform double in [0, 1); the shares are cumulative in split order.
  const double u = double(mix64(hash) >> 11) * (1.0 / 9007199254740992.0);
  if (u < splits.share[0]) return Split::kTrain;
  if (u < splits.share[0] + splits.share[1]) return Split::kVal;
  // Rounding of shares that sum to 1 within 1e-9 must not reach an empty split.
  if (splits.share[2] > 0.0) return Split::kTest;
  return splits.share[1] > 0.0 ? Split::kVal : Split::kTrain;
}

uint64_t renderSeed(uint64_t seed, uint64_t pose_id) {
  return hashKeys(seed, pose_id, 0x72656e646572ULL);
}

// ---------------------------------------------------------------------------------------------
// Collision checks

namespace {

struct RayHit {
  bool hit{false};
  unsigned geom{0}, prim{0};
  float t{0.0f};
};

RayHit castRay(RTCScene scene, const Vector3& o, const Vector3& d, float tnear) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = float(o.x()), rh.ray.org_y = float(o.y()), rh.ray.org_z = float(o.z());
  rh.ray.dir_x = float(d.x()), rh.ray.dir_y = float(d.y()), rh.ray.dir_z = float(d.z());
  rh.ray.tnear = tnear;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &ctx, &rh);
  RayHit h;
  h.hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  h.geom = rh.hit.geomID;
  h.prim = rh.hit.primID;
  h.t = rh.ray.tfar;
  return h;
}

}  // namespace

CollisionChecker::CollisionChecker(const Scene& scene, const RayScene& rays) : scene_(scene), rays_(rays) {
  top_z_ = scene.seabedZ();
  for (const auto& v : scene.seabed_relief.vertices) top_z_ = std::max(top_z_, double(v.z()));
  for (const auto& a : scene.assets) {
    const Isometry3 X = a.pose();
    for (const auto& v : a.mesh.vertices) top_z_ = std::max(top_z_, (X * v.cast<double>()).z());
  }
  top_z_ += 10.0;
}

double CollisionChecker::seabedHeight(double x, double y) const {
  // Straight down from above everything; asset hits are stepped over (geometry 0 is the seabed).
  const Vector3 o(x, y, top_z_), d(0.0, 0.0, -1.0);
  float tnear = 0.0f;
  for (int guard = 0; guard < 1000; ++guard) {
    const RayHit h = castRay(rays_.handle(), o, d, tnear);
    if (!h.hit) return scene_.seabedZ();
    if (h.geom == 0) return top_z_ - double(h.t);
    tnear = h.t + 1e-4f;
  }
  return scene_.seabedZ();
}

bool CollisionChecker::insideMesh(const Vector3& p) const {
  // Every asset part is a closed solid with outward normals (assets/README.md), so a ray from a
  // point outside every part first meets a face from its front. Seen from the back, p is inside
  // that part. Interpenetrating parts can hide this along one direction, hence three.
  static const Vector3 kDirs[3] = {Vector3(0, 0, 1), Vector3(1, 0, 0), Vector3(0, -1, 0)};
  for (const Vector3& d : kDirs) {
    const RayHit h = castRay(rays_.handle(), p, d, 0.0f);
    if (!h.hit || h.geom == 0 || h.geom > scene_.assets.size()) continue;
    const AssetModel& a = scene_.assets[h.geom - 1];
    const auto& t = a.mesh.triangles[h.prim];
    const Eigen::Vector3f n_A =
        (a.mesh.vertices[t[1]] - a.mesh.vertices[t[0]]).cross(a.mesh.vertices[t[2]] - a.mesh.vertices[t[0]]);
    const Vector3 n_M = a.pose().linear() * n_A.cast<double>();
    if (n_M.dot(d) > 0.0) return true;
  }
  return false;
}

std::optional<DiscardReason> CollisionChecker::check(const Vector3& p, double radius) const {
  const double ground = seabedHeight(p.x(), p.y());
  if (p.z() < ground) return DiscardReason::kBelowSeabed;
  if (insideMesh(p)) return DiscardReason::kInsideMesh;
  if (p.z() - ground < radius) return DiscardReason::kNearSeabed;
  // clearance() works in float and returns its (rounded) query radius when nothing is nearer:
  // query a little further so "nothing within" never reads as "just within".
  if (radius > 0.0 && rays_.clearance(p, radius + 0.01) < radius) return DiscardReason::kNearMesh;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Planning

namespace {

// Keys of the per-pose hash streams (arbitrary distinct constants).
constexpr uint64_t kJitterKey = 0x6a6974746572ULL;
constexpr uint64_t kSplitKey = 0x73706c6974ULL;
constexpr uint64_t kNoneKey = 0x6e6f6e65ULL;

double symmetric(uint64_t h, double half_width) {
  return half_width * (2.0 * double(uniformFromHash(h)) - 1.0);
}

// True when no asset of the scene can fall inside the fan of a sonar at X_MS (conservative:
// each asset is a vertical cylinder around its footprint with a margin).
bool fanMissesEveryAsset(const Scene& scene, const Isometry3& X_MS, const SonarConfig& sonar) {
  const Vector3 o = X_MS.translation();
  const Vector3 x = X_MS.linear().col(0);
  const double boresight = std::atan2(x.y(), x.x());
  for (const auto& a : scene.assets) {
    const Vector3 c = a.pose().translation();
    const double r = 0.5 * a.footprint_m.norm() + 1.0;
    const double d = std::hypot(c.x() - o.x(), c.y() - o.y());
    if (d - r > sonar.max_range_m) continue;
    if (d <= r) return false;
    const double rel = std::abs(wrapAngle(std::atan2(c.y() - o.y(), c.x() - o.x()) - boresight));
    if (rel - std::asin(r / d) > sonar.horizontal_fov_rad / 2 + degToRad(2.0)) continue;
    return false;
  }
  return true;
}

}  // namespace

PosePlan planPoses(const Scene& scene, const RayScene& rays, const SonarConfig& sonar, const DatasetConfig& cfg) {
  cfg.validateAgainst(scene, sonar, cfg.source.empty() ? "dataset" : cfg.source);
  const CollisionChecker checker(scene, rays);
  const GridSpec& g = cfg.grid;
  const JitterSpec& jit = cfg.jitter;
  const double max_d = g.maxDistance(sonar.max_range_m);
  const int n = int(std::floor(max_d / g.spacing_m + 1e-9));
  PosePlan plan;
  char name[512];

  for (size_t j : cfg.selectedAssets(scene)) {
    const AssetModel& asset = scene.assets[j];
    const Vector3 c = asset.pose().translation();
    const double ca = std::cos(asset.spec.pose.yaw), sa = std::sin(asset.spec.pose.yaw);
    const uint64_t asset_key = fnv1a64(asset.spec.name);
    int grid_index = 0;
    // The grid is offset by half a spacing along the asset's x axis, so no point lies on the
    // asset frame's diagonals, which are the place regions' boundaries: on the plain grid 8 %
    // of the points sat on them, and rounding (or the jitter) picked their region class.
    for (int gi = -n - 1; gi <= n; ++gi)
      for (int gj = -n; gj <= n; ++gj) {
        const double ox = (gi + 0.5) * g.spacing_m, oy = gj * g.spacing_m;
        const double dist = std::hypot(ox, oy);
        if (dist < g.min_distance_m - 1e-9 || dist > max_d + 1e-9) continue;
        const int index = grid_index++;
        ++plan.grid_points;
        // All altitudes and views of a grid point share its split: they are near-duplicates
        // and must not straddle train and val. With split blocks, so do the grid points of a
        // block (views from neighbouring points differ by a few degrees of bearing).
        int64_t si = gi, sj = gj;
        if (cfg.splits.block_m > 0.0) {
          si = int64_t(std::floor(ox / cfg.splits.block_m));
          sj = int64_t(std::floor(oy / cfg.splits.block_m));
        }
        const Split split =
            splitOfHash(hashKeys(cfg.seed, kSplitKey, asset_key, hashKeys(uint64_t(si), uint64_t(sj))), cfg.splits);
        for (size_t ai = 0; ai < g.altitudes_m.size(); ++ai)
          for (size_t vi = 0; vi < g.view_offsets_rad.size(); ++vi) {
            DatasetPose p;
            std::snprintf(name, sizeof name, "%s_g%04d_a%zu_v%zu", asset.spec.name.c_str(), index, ai, vi);
            p.name = name;
            p.id = fnv1a64(p.name);
            p.kind = PoseKind::kObject;
            p.asset = int(j);
            p.grid_index = index;
            p.grid_i = gi, p.grid_j = gj;
            p.altitude_index = int(ai);
            p.view_index = int(vi);
            p.altitude_m = g.altitudes_m[ai];
            p.split = split;
            const uint64_t h = hashKeys(cfg.seed, kJitterKey, p.id);
            Pose3& v = p.vehicle;
            v.x = c.x() + ca * ox - sa * oy + symmetric(hashKeys(h, 1), jit.position_m);
            v.y = c.y() + sa * ox + ca * oy + symmetric(hashKeys(h, 2), jit.position_m);
            v.z = checker.seabedHeight(v.x, v.y) + p.altitude_m + symmetric(hashKeys(h, 3), jit.altitude_m);
            v.yaw = wrapAngle(std::atan2(c.y() - v.y, c.x() - v.x) - sonar.mount_yaw_rad + g.view_offsets_rad[vi] +
                              symmetric(hashKeys(h, 4), jit.yaw_rad));
            v.pitch = symmetric(hashKeys(h, 5), jit.tilt_rad);
            if (const auto why = checker.check(Vector3(v.x, v.y, v.z), g.vehicle_radius_m)) {
              ++plan.discarded_object[size_t(*why)];
              continue;
            }
            ++plan.object_poses[size_t(split)];
            plan.poses.push_back(std::move(p));
          }
      }
  }

  // None poses: uniform over the plant area (the selected assets' bounding box grown by the
  // annulus), at the configured altitudes, any heading; kept when the fan cannot contain an
  // asset. Candidates are drawn in a fixed sequence and fill per-split quotas, so the result
  // depends on nothing but the config.
  long wanted = 0;
  for (int s = 0; s < kNumSplits; ++s) {
    plan.none_requested[size_t(s)] = cfg.none.per_split
                                         ? (*cfg.none.per_split)[size_t(s)]
                                         : long(std::llround(cfg.none.ratio * double(plan.object_poses[size_t(s)])));
    if (cfg.splits.share[size_t(s)] <= 0.0) plan.none_requested[size_t(s)] = 0;
    wanted += plan.none_requested[size_t(s)];
  }
  if (wanted > 0) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (size_t j : cfg.selectedAssets(scene)) {
      const Vector3 c = scene.assets[j].pose().translation();
      x0 = std::min(x0, c.x() - max_d), x1 = std::max(x1, c.x() + max_d);
      y0 = std::min(y0, c.y() - max_d), y1 = std::max(y1, c.y() + max_d);
    }
    const Isometry3 X_BS = sonar.mountPose();
    long found = 0;
    const long max_candidates = 1000 + 500 * wanted;
    for (long k = 0; k < max_candidates && found < wanted; ++k) {
      const uint64_t h = hashKeys(cfg.seed, kNoneKey, uint64_t(k));
      const Split split = splitOfHash(hashKeys(h, 0), cfg.splits);
      if (plan.none_planned[size_t(split)] >= plan.none_requested[size_t(split)]) continue;
      ++plan.none_candidates;
      DatasetPose p;
      std::snprintf(name, sizeof name, "none_c%06ld", k);
      p.name = name;
      p.id = fnv1a64(p.name);
      p.kind = PoseKind::kNone;
      p.grid_index = int(k);
      p.altitude_index =
          int(std::min<double>(double(g.altitudes_m.size() - 1),
                               std::floor(double(uniformFromHash(hashKeys(h, 1))) * double(g.altitudes_m.size()))));
      p.altitude_m = g.altitudes_m[size_t(p.altitude_index)];
      p.split = split;
      Pose3& v = p.vehicle;
      v.x = x0 + (x1 - x0) * double(uniformFromHash(hashKeys(h, 2)));
      v.y = y0 + (y1 - y0) * double(uniformFromHash(hashKeys(h, 3)));
      v.z = checker.seabedHeight(v.x, v.y) + p.altitude_m;
      v.yaw = wrapAngle(2.0 * kPi * double(uniformFromHash(hashKeys(h, 4))));
      if (!fanMissesEveryAsset(scene, v.toIsometry() * X_BS, sonar)) {
        ++plan.none_rejected_visible;
        continue;
      }
      if (const auto why = checker.check(Vector3(v.x, v.y, v.z), g.vehicle_radius_m)) {
        ++plan.discarded_none[size_t(*why)];
        continue;
      }
      ++plan.none_planned[size_t(split)];
      ++found;
      plan.poses.push_back(std::move(p));
    }
  }
  return plan;
}

}  // namespace flsim
