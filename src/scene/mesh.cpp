#include "flsim/scene/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <assimp/Importer.hpp>
#include <cmath>

#include <cerrno>
#include <csignal>
#include <cstring>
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

namespace {

TriangleMesh importInProcess(const std::string& path, const std::string& up_axis, double scale) {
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

bool writeAll(int fd, const void* data, size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= size_t(w);
  }
  return true;
}

std::string readAll(int fd) {
  std::string out;
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    out.append(buf, size_t(r));
  }
  return out;
}

// The child's limits. A sanitizer runtime reserves terabytes of address space, so the memory
// cap applies only to ordinary builds; the time limit always does.
constexpr unsigned kImportSeconds = 120;
constexpr rlim_t kImportBytes = rlim_t(3) << 30;

}  // namespace

TriangleMesh loadMesh(const std::string& path, const std::string& up_axis, double scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": mesh file not found");
  require(up_axis == "z" || up_axis == "y", path + ": up_axis must be \"z\" or \"y\", got \"" + up_axis + "\"");

  // Import in a child process. Importers of untrusted files can crash, loop or allocate without
  // bound on malformed input (fuzzing found a Collada file on which assimp 5.2 allocates ~19 GB
  // over minutes); in a child under a memory cap and a time limit, every such case ends as a
  // clean error here, and whatever the importer leaks goes with the child. The child sends
  // back either the mesh or the error message through a pipe.
  int fds[2];
  if (::pipe(fds) != 0) throw Error(path + ": cannot read mesh: pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(path + ": cannot read mesh: fork failed");
  }
  if (pid == 0) {
    ::close(fds[0]);
#if !defined(__SANITIZE_ADDRESS__) && !(defined(__has_feature) && __has_feature(address_sanitizer))
    const rlimit mem{kImportBytes, kImportBytes};
    ::setrlimit(RLIMIT_AS, &mem);
#endif
    ::alarm(kImportSeconds);
    std::string message;
    TriangleMesh m;
    try {
      m = importInProcess(path, up_axis, scale);
    } catch (const Error& e) {
      message = e.what();
    } catch (const std::bad_alloc&) {
      message = path + ": cannot read mesh: out of memory (limit " + std::to_string(kImportBytes >> 20) + " MB)";
    } catch (const std::exception& e) {
      message = path + ": cannot read mesh: " + e.what();
    }
    const uint64_t header[3] = {message.size(), m.vertices.size(), m.triangles.size()};
    bool ok = writeAll(fds[1], header, sizeof header) && writeAll(fds[1], message.data(), message.size());
    ok = ok && writeAll(fds[1], m.vertices.data(), m.vertices.size() * sizeof(Eigen::Vector3f));
    ok = ok && writeAll(fds[1], m.triangles.data(), m.triangles.size() * sizeof(std::array<uint32_t, 3>));
    ::_exit(ok ? 0 : 1);
  }
  ::close(fds[1]);
  const std::string bytes = readAll(fds[0]);
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    throw Error(path + ": cannot read mesh: " +
                (sig == SIGALRM ? "the importer took longer than " + std::to_string(kImportSeconds) + " s"
                                : "the importer crashed (signal " + std::to_string(sig) + ")"));
  }
  uint64_t header[3] = {0, 0, 0};
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.size() < sizeof header)
    throw Error(path + ": cannot read mesh: the importer failed");
  std::memcpy(header, bytes.data(), sizeof header);
  const size_t need =
      sizeof header + header[0] + header[1] * sizeof(Eigen::Vector3f) + header[2] * sizeof(std::array<uint32_t, 3>);
  if (bytes.size() != need) throw Error(path + ": cannot read mesh: truncated importer output");
  if (header[0] > 0) throw Error(bytes.substr(sizeof header, header[0]));
  TriangleMesh mesh;
  mesh.vertices.resize(header[1]);
  mesh.triangles.resize(header[2]);
  const char* p = bytes.data() + sizeof header;
  std::memcpy(static_cast<void*>(mesh.vertices.data()), p, header[1] * sizeof(Eigen::Vector3f));
  std::memcpy(mesh.triangles.data(), p + header[1] * sizeof(Eigen::Vector3f),
              header[2] * sizeof(std::array<uint32_t, 3>));
  return mesh;
}

}  // namespace flsim
