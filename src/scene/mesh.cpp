#include "flsim/scene/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>

#include "flsim/util/error.h"

namespace flsim {

Eigen::Vector3f TriangleMesh::min() const {
  if (vertices.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f m = vertices.front();
  for (const auto& v : vertices) m = m.cwiseMin(v);
  return m;
}

Eigen::Vector3f TriangleMesh::max() const {
  if (vertices.empty()) return Eigen::Vector3f::Zero();
  Eigen::Vector3f m = vertices.front();
  for (const auto& v : vertices) m = m.cwiseMax(v);
  return m;
}

TriangleMesh loadMesh(const std::string& path, const std::string& up_axis, double scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": mesh file not found");
  require(up_axis == "z" || up_axis == "y", path + ": up_axis must be \"z\" or \"y\", got \"" + up_axis + "\"");

  Assimp::Importer importer;
  // Keep Collada files in their own axes (we handle up_axis ourselves, uniformly for all formats).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                                  aiProcess_SortByPType | aiProcess_FindDegenerates | aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw Error(path + ": cannot read mesh: " + importer.GetErrorString());

  TriangleMesh mesh;
  const float s = static_cast<float>(scale);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<uint32_t>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw Error(path + ": vertex " + std::to_string(v) + " is not finite");
      // y-up to z-up is a +90 degree turn about x: (x, y, z) -> (x, -z, y).
      const Eigen::Vector3f q = up_axis == "y" ? Eigen::Vector3f(p.x, -p.z, p.y) : Eigen::Vector3f(p.x, p.y, p.z);
      mesh.vertices.push_back(q * s);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty()) throw Error(path + ": mesh has no triangles");
  return mesh;
}

}  // namespace flsim
