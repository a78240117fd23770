#pragma once
// A loaded scene: the description plus every asset's mesh, material and footprint, resolved
// and checked. This is the immutable model the ray scene is built from.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "flsim/scene/mesh.h"
#include "flsim/scene/scene_description.h"

namespace flsim {

/// One asset ready to render: mesh in the asset frame (scaled), its material and footprint.
struct AssetModel {
  AssetSpec spec;
  TriangleMesh mesh;
  Material material;
  Vector2 footprint_m{0.0, 0.0};  // [m] x (length) and y (width) extent in the asset frame

  /// X_MA, the asset frame in the map frame.
  Isometry3 pose() const { return spec.pose.toIsometry(); }
};

struct Scene {
  SceneDescription description;
  std::vector<AssetModel> assets;
  TriangleMesh seabed_relief;  // heightmap surface in M (empty when the seabed is flat)

  /// Index of the asset named `name`; throws Error when there is none.
  size_t assetIndex(const std::string& name) const;
  /// z of the seabed plane in M.
  double seabedZ() const { return -description.seabed.depth_m; }
};

/// Reads a scene YAML file, loads its meshes and heightmap. Throws Error naming the file, key
/// and value for malformed YAML, unknown keys, impossible values and missing files.
Scene loadScene(const std::string& path);

/// Parses a scene description (no files are read). `where` prefixes errors; `base_dir`
/// resolves relative mesh and heightmap paths.
SceneDescription parseSceneDescription(const YAML::Node& root, const std::string& where, const std::string& base_dir);

/// Loads meshes and the heightmap of a description and checks cross references.
Scene buildScene(SceneDescription description);

/// Adds an asset with an in-memory mesh (tests, point targets); footprint from the mesh when
/// `spec.footprint_m` is unset.
void addAsset(Scene& scene, AssetSpec spec, TriangleMesh mesh, Material material);

/// Axis-aligned box [-lx/2, lx/2] x [-ly/2, ly/2] x [0, lz] with outward-facing triangles.
TriangleMesh makeBoxMesh(double lx, double ly, double lz);
/// UV sphere of `radius` centred on the origin.
TriangleMesh makeSphereMesh(double radius, int segments);
/// Vertical cylinder of `radius` on z in [0, height] with `segments` sides, capped.
TriangleMesh makeCylinderMesh(double radius, double height, int segments);

}  // namespace flsim
