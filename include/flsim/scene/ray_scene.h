#pragma once
// The Embree acceleration structure of a scene: geometry 0 is the seabed, geometry 1 + j is
// asset j, so every hit knows which asset it is (instance id = geometry id + 1: 1 seabed,
// 2 + j asset j; 0 is reserved for "no echo"). Immutable after construction and safe to
// query from many threads.
#include <embree3/rtcore.h>

#include <cstdint>
#include <vector>

#include "flsim/scene/scene.h"
#include "flsim/scene/seabed_texture.h"

namespace flsim {

/// Acoustic properties of one Embree geometry, indexed by geometry id.
struct SurfaceInfo {
  float reflectivity{0.5f};  // [-]
  float specular{0.0f};      // [-] specular share
  float inv_two_s2{5.0f};    // 1 / (2 roughness^2) for the specular lobe
  uint16_t instance_id{0};   // ground-truth id (1 seabed, 2 + j asset j)
  bool textured{false};      // perturb the normal with the seabed micro-relief
};

class RayScene {
 public:
  /// Builds the BVH. Throws Error if Embree fails.
  explicit RayScene(const Scene& scene);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  RTCScene handle() const { return scene_; }
  const SurfaceInfo& surface(unsigned geom_id) const { return surfaces_[geom_id]; }
  const std::vector<SurfaceInfo>& surfaces() const { return surfaces_; }
  const SeabedTexture& seabedTexture() const { return texture_; }
  /// Number of assets (geometries minus the seabed).
  size_t assetCount() const { return surfaces_.size() - 1; }

  /// Distance [m] from `p_M` to the nearest asset or seabed surface, capped at `max_m`.
  double clearance(const Vector3& p_M, double max_m) const;

 private:
  unsigned attach(const std::vector<Eigen::Vector3f>& v, const std::vector<std::array<uint32_t, 3>>& t);

  RTCDevice device_{nullptr};
  RTCScene scene_{nullptr};
  std::vector<SurfaceInfo> surfaces_;
  SeabedTexture texture_;
  // Map-frame triangles per geometry, kept for point queries (clearance).
  std::vector<std::vector<Eigen::Vector3f>> vertices_;
  std::vector<std::vector<std::array<uint32_t, 3>>> triangles_;
};

}  // namespace flsim
