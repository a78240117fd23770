// loadMesh over every supported fixture format, and the procedural box / cylinder meshes.
#include "flsim/scene/mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "flsim/geometry/pose.h"
#include "flsim/scene/scene.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

std::string fixture(const std::string& name) {
  return std::string(FLSIM_SOURCE_DIR) + "/tests/fixtures/meshes/" + name;
}

// Sum of signed tetrahedron volumes: the enclosed volume of a closed mesh, positive when every
// triangle faces outwards.
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

void expectVecNear(const Eigen::Vector3f& a, const Eigen::Vector3f& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

std::string errorOf(const std::string& path, const std::string& up = "z") {
  try {
    loadMesh(path, up);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no flsim::Error for " << path;
  return "";
}

class MeshFormats : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshFormats, BoxFixtureHasTwelveTrianglesAndKnownBounds) {
  const TriangleMesh m = loadMesh(fixture("box." + GetParam()));
  EXPECT_EQ(m.triangles.size(), 12u);
  expectVecNear(m.min(), Eigen::Vector3f(-1.0f, -0.5f, 0.0f), 1e-5);
  expectVecNear(m.max(), Eigen::Vector3f(1.0f, 0.5f, 2.0f), 1e-5);
  for (const auto& t : m.triangles)
    for (uint32_t i : t) ASSERT_LT(i, m.vertices.size());
  // The fixtures face outwards, like makeBoxMesh: volume 2 x 1 x 2.
  EXPECT_NEAR(signedVolume(m), 4.0, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, MeshFormats, ::testing::Values("obj", "stl", "ply", "gltf", "dae"));

// A node's transform is applied: the Collada box under a node turned 90 deg about z and moved
// by (3, 4, 5) lands there.
TEST(LoadMesh, NodeTransformsAreApplied) {
  std::ifstream in(fixture("box.dae"));
  std::stringstream text;
  text << in.rdbuf();
  std::string dae = text.str();
  const std::string identity = "<matrix sid=\"transform\">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>";
  const size_t at = dae.find(identity);
  ASSERT_NE(at, std::string::npos);
  dae.replace(at, identity.size(), "<matrix sid=\"transform\">0 -1 0 3 1 0 0 4 0 0 1 5 0 0 0 1</matrix>");
  const std::string path = ::testing::TempDir() + "/flsim_moved_box_" + std::to_string(::getpid()) + ".dae";
  std::ofstream(path) << dae;
  const TriangleMesh m = loadMesh(path);
  std::filesystem::remove(path);
  EXPECT_EQ(m.triangles.size(), 12u);
  // x' = -y + 3, y' = x + 4, z' = z + 5 of the box [-1, 1] x [-0.5, 0.5] x [0, 2].
  expectVecNear(m.min(), Eigen::Vector3f(2.5f, 3.0f, 5.0f), 1e-5);
  expectVecNear(m.max(), Eigen::Vector3f(3.5f, 5.0f, 7.0f), 1e-5);
}

// The fraction of `m`'s vertices (x, y, z) whose turn by 180 deg about z, (-x, -y, z), is also
// one of its vertices (within 0.02 mm: the files' coordinates are in micrometres, read as floats).
double halfTurnSymmetry(const TriangleMesh& m) {
  const auto cell = [](float x) { return long(std::lround(double(x) * 1e5)); };
  std::set<std::array<long, 3>> at;
  for (const auto& v : m.vertices) at.insert({cell(v.x()), cell(v.y()), cell(v.z())});
  long found = 0;
  for (const auto& v : m.vertices) {
    const std::array<long, 3> c = {cell(-v.x()), cell(-v.y()), cell(v.z())};
    bool hit = false;
    for (long dx = -1; dx <= 1 && !hit; ++dx)
      for (long dy = -1; dy <= 1 && !hit; ++dy)
        for (long dz = -1; dz <= 1 && !hit; ++dz) hit = at.count({c[0] + dx, c[1] + dy, c[2] + dz}) > 0;
    found += hit;
  }
  return m.vertices.empty() ? 0.0 : double(found) / double(m.vertices.size());
}

// The bundled assets as assets/README.md describes them: 2-8 m across, resting on z = 0 with a
// centred footprint, real detail (hundreds of triangles and more), x the long axis; the
// manifold and the protection cover symmetric under a half turn, the wellhead and the PLET not.
struct BundledAsset {
  const char* name;
  bool symmetric;
};
void PrintTo(const BundledAsset& a, std::ostream* os) {
  *os << a.name;
}
class BundledAssets : public ::testing::TestWithParam<BundledAsset> {};

TEST_P(BundledAssets, SizeDetailAndSymmetryAsDocumented) {
  const BundledAsset a = GetParam();
  const TriangleMesh m = loadMesh(std::string(FLSIM_SOURCE_DIR) + "/assets/" + a.name + ".obj");
  const Eigen::Vector3f lo = m.min(), hi = m.max(), extent = hi - lo;
  EXPECT_GE(extent.maxCoeff(), 2.0f);
  EXPECT_LE(extent.maxCoeff(), 8.0f);
  EXPECT_GE(extent.x(), extent.y());
  EXPECT_NEAR(lo.z(), 0.0f, 1e-6);
  EXPECT_NEAR(lo.x() + hi.x(), 0.0f, 1e-5);
  EXPECT_NEAR(lo.y() + hi.y(), 0.0f, 1e-5);
  EXPECT_GE(m.triangles.size(), 300u);
  EXPECT_LE(m.triangles.size(), 20000u);
  long degenerate = 0, not_finite = 0;
  for (const auto& v : m.vertices) not_finite += !v.allFinite();
  for (const auto& t : m.triangles)
    degenerate += (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm() < 1e-10f;
  EXPECT_EQ(not_finite, 0);
  EXPECT_EQ(degenerate, 0);
  const double symmetry = halfTurnSymmetry(m);
  if (a.symmetric)
    EXPECT_EQ(symmetry, 1.0);
  else
    EXPECT_LT(symmetry, 0.9);
}

INSTANTIATE_TEST_SUITE_P(Assets, BundledAssets,
                         ::testing::Values(BundledAsset{"manifold", true}, BundledAsset{"protection_cover", true},
                                           BundledAsset{"wellhead", false}, BundledAsset{"plet", false}),
                         [](const ::testing::TestParamInfo<BundledAsset>& i) { return std::string(i.param.name); });

TEST(LoadMesh, YUpRotatesOntoZUp) {
  const TriangleMesh z = loadMesh(fixture("box.obj"), "z");
  const TriangleMesh y = loadMesh(fixture("box.obj"), "y");
  ASSERT_EQ(z.vertices.size(), y.vertices.size());
  ASSERT_EQ(z.triangles.size(), y.triangles.size());
  for (size_t i = 0; i < z.vertices.size(); ++i) {
    const Eigen::Vector3f& p = z.vertices[i];
    expectVecNear(y.vertices[i], Eigen::Vector3f(p.x(), -p.z(), p.y()), 1e-6);
  }
  // (x, y, z) -> (x, -z, y): bounds x [-1, 1], y [-2, 0], z [-0.5, 0.5].
  expectVecNear(y.min(), Eigen::Vector3f(-1.0f, -2.0f, -0.5f), 1e-5);
  expectVecNear(y.max(), Eigen::Vector3f(1.0f, 0.0f, 0.5f), 1e-5);
  // A proper rotation keeps the triangles facing outwards.
  EXPECT_NEAR(signedVolume(y), 4.0, 1e-4);
}

TEST(LoadMesh, ScaleMultiplies) {
  const TriangleMesh one = loadMesh(fixture("box.obj"));
  const TriangleMesh big = loadMesh(fixture("box.obj"), "z", 2.5);
  ASSERT_EQ(one.vertices.size(), big.vertices.size());
  for (size_t i = 0; i < one.vertices.size(); ++i) expectVecNear(big.vertices[i], 2.5f * one.vertices[i], 1e-6);
  expectVecNear(big.min(), Eigen::Vector3f(-2.5f, -1.25f, 0.0f), 1e-5);
  expectVecNear(big.max(), Eigen::Vector3f(2.5f, 1.25f, 5.0f), 1e-5);
  EXPECT_NEAR(signedVolume(big), 4.0 * 2.5 * 2.5 * 2.5, 1e-3);
}

TEST(LoadMesh, BrokenFileThrowsNamingFile) {
  const std::string msg = errorOf(fixture("broken.obj"));
  EXPECT_NE(msg.find("broken.obj"), std::string::npos) << msg;
}

TEST(LoadMesh, EmptyFileThrowsNamingFile) {
  const std::string msg = errorOf(fixture("empty.obj"));
  EXPECT_NE(msg.find("empty.obj"), std::string::npos) << msg;
}

TEST(LoadMesh, MissingFileThrowsNamingFile) {
  const std::string msg = errorOf(fixture("no_such_mesh.obj"));
  EXPECT_NE(msg.find("no_such_mesh.obj"), std::string::npos) << msg;
}

TEST(LoadMesh, BadUpAxisThrowsNamingFile) {
  const std::string msg = errorOf(fixture("box.obj"), "x");
  EXPECT_NE(msg.find("box.obj"), std::string::npos) << msg;
  EXPECT_NE(msg.find("up_axis"), std::string::npos) << msg;
}

TEST(TriangleMesh, EmptyBoundsAreZero) {
  const TriangleMesh m;
  EXPECT_EQ(m.min(), Eigen::Vector3f::Zero());
  EXPECT_EQ(m.max(), Eigen::Vector3f::Zero());
}

TEST(MakeBoxMesh, BoundsAndOutwardNormals) {
  const double lx = 3.0, ly = 1.5, lz = 0.8;
  const TriangleMesh m = makeBoxMesh(lx, ly, lz);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  expectVecNear(m.min(), Eigen::Vector3f(-1.5f, -0.75f, 0.0f), 1e-6);
  expectVecNear(m.max(), Eigen::Vector3f(1.5f, 0.75f, 0.8f), 1e-6);
  EXPECT_NEAR(signedVolume(m), lx * ly * lz, 1e-5);
  // Every face normal points away from the box centre.
  const Eigen::Vector3d centre(0.0, 0.0, lz / 2);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    EXPECT_GT(n.norm(), 0.0);
    EXPECT_GT(n.dot((a + b + c) / 3.0 - centre), 0.0);
  }
}

TEST(MakeBoxMesh, VolumeOffOrigin) {
  // The divergence-theorem volume does not depend on where the box sits.
  TriangleMesh m = makeBoxMesh(2.0, 2.0, 2.0);
  for (auto& v : m.vertices) v += Eigen::Vector3f(5.0f, -3.0f, 7.0f);
  EXPECT_NEAR(signedVolume(m), 8.0, 1e-4);
}

TEST(MakeCylinderMesh, BoundsAndOutwardNormals) {
  const double r = 0.6, h = 2.0;
  const int n = 32;
  const TriangleMesh m = makeCylinderMesh(r, h, n);
  EXPECT_EQ(m.triangles.size(), size_t(4 * n));
  // n = 32 is a multiple of 4, so the polygon reaches +-r on both axes.
  expectVecNear(m.min(), Eigen::Vector3f(-0.6f, -0.6f, 0.0f), 1e-6);
  expectVecNear(m.max(), Eigen::Vector3f(0.6f, 0.6f, 2.0f), 1e-6);
  // All side vertices lie on the circle of radius r.
  for (const auto& v : m.vertices) {
    const double rho = std::hypot(v.x(), v.y());
    EXPECT_TRUE(std::abs(rho - r) < 1e-6 || rho < 1e-6) << rho;
  }
  // Volume of the inscribed prism: n/2 r^2 sin(2 pi / n) h, positive (outward faces).
  const double prism = 0.5 * n * r * r * std::sin(2.0 * kPi / n) * h;
  EXPECT_NEAR(signedVolume(m), prism, 1e-5);
  const Eigen::Vector3d centre(0.0, 0.0, h / 2);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0 - centre), 0.0);
  }
}

}  // namespace
}  // namespace flsim
