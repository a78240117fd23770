#pragma once
// Triangle meshes loaded through assimp (OBJ, STL, PLY, glTF, Collada, ...).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace flsim {

/// An indexed triangle mesh in one frame (the asset frame once loaded).
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;           // [m]
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into vertices

  Eigen::Vector3f min() const;  // axis-aligned bounds; zero for an empty mesh
  Eigen::Vector3f max() const;
};

/// Loads every mesh of a file, with node transforms applied, triangulated, converted so that z
/// is up (`up_axis` "y" rotates +y onto +z, the glTF convention) and scaled by `scale`. Throws
/// Error naming the file when it is missing, unreadable or holds no triangles.
TriangleMesh loadMesh(const std::string& path, const std::string& up_axis = "z", double scale = 1.0);

}  // namespace flsim
