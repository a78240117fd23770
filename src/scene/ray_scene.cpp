#include "flsim/scene/ray_scene.h"

#include <algorithm>
#include <limits>
#include <string>

#include "flsim/util/error.h"

namespace flsim {
namespace {

void embreeError(void*, RTCError code, const char* str) {
  // Reported through rtcGetDeviceError below; nothing to do here but keep Embree quiet.
  (void)code;
  (void)str;
}

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3f closestOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct PointQueryData {
  const RayScene* scene;
  const std::vector<std::vector<Eigen::Vector3f>>* vertices;
  const std::vector<std::vector<std::array<uint32_t, 3>>>* triangles;
  float best;
};

bool pointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<PointQueryData*>(args->userPtr);
  const auto& v = (*data->vertices)[args->geomID];
  const auto& t = (*data->triangles)[args->geomID][args->primID];
  const Eigen::Vector3f p(args->query->x, args->query->y, args->query->z);
  const float d = (closestOnTriangle(p, v[t[0]], v[t[1]], v[t[2]]) - p).norm();
  if (d < args->query->radius) {
    args->query->radius = d;
    data->best = d;
    return true;  // the query radius shrank
  }
  return false;
}

}  // namespace

RayScene::RayScene(const Scene& scene) : texture_(scene.description.seabed) {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw Error("Embree: cannot create device");
  rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);

  // Seabed: the heightmap relief (if any) plus a flat plane around everything, wide enough that
  // no ray of a sonar anywhere in the plant leaves it. The plane lies at or below the relief.
  const SeabedSpec& sb = scene.description.seabed;
  double extent = 500.0;
  for (const auto& a : scene.assets)
    extent = std::max(extent, std::max(std::abs(a.spec.pose.x), std::abs(a.spec.pose.y)) + 500.0);
  std::vector<Eigen::Vector3f> sv = scene.seabed_relief.vertices;
  std::vector<std::array<uint32_t, 3>> st = scene.seabed_relief.triangles;
  const auto base = static_cast<uint32_t>(sv.size());
  const auto e = static_cast<float>(extent), z = static_cast<float>(-sb.depth_m);
  sv.emplace_back(-e, -e, z);
  sv.emplace_back(e, -e, z);
  sv.emplace_back(e, e, z);
  sv.emplace_back(-e, e, z);
  st.push_back({base, base + 1, base + 2});
  st.push_back({base, base + 2, base + 3});
  attach(sv, st);
  SurfaceInfo seabed;
  seabed.reflectivity = static_cast<float>(sb.reflectivity);
  seabed.specular = 0.0f;
  seabed.instance_id = 1;
  seabed.textured = true;
  surfaces_.push_back(seabed);

  for (size_t j = 0; j < scene.assets.size(); ++j) {
    const AssetModel& a = scene.assets[j];
    const Eigen::Isometry3f X_MA = a.pose().cast<float>();
    std::vector<Eigen::Vector3f> v;
    v.reserve(a.mesh.vertices.size());
    for (const auto& p : a.mesh.vertices) v.push_back(X_MA * p);
    attach(v, a.mesh.triangles);
    SurfaceInfo s;
    s.reflectivity = static_cast<float>(a.material.reflectivity);
    s.specular = static_cast<float>(a.material.specular);
    s.inv_two_s2 = static_cast<float>(1.0 / (2.0 * a.material.roughness * a.material.roughness));
    s.instance_id = static_cast<uint16_t>(2 + j);
    surfaces_.push_back(s);
  }
  rtcCommitScene(scene_);
  const RTCError err = rtcGetDeviceError(device_);
  if (err != RTC_ERROR_NONE) throw Error("Embree: scene build failed (error " + std::to_string(err) + ")");
}

unsigned RayScene::attach(const std::vector<Eigen::Vector3f>& v, const std::vector<std::array<uint32_t, 3>>& t) {
  RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), v.size()));
  auto* ib = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), t.size()));
  if (!vb || !ib) throw Error("Embree: cannot allocate geometry buffers");
  for (size_t i = 0; i < v.size(); ++i) vb[3 * i] = v[i].x(), vb[3 * i + 1] = v[i].y(), vb[3 * i + 2] = v[i].z();
  for (size_t i = 0; i < t.size(); ++i) ib[3 * i] = t[i][0], ib[3 * i + 1] = t[i][1], ib[3 * i + 2] = t[i][2];
  rtcSetGeometryPointQueryFunction(g, pointQueryCallback);
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(scene_, g);
  rtcReleaseGeometry(g);
  vertices_.push_back(v);
  triangles_.push_back(t);
  return id;
}

RayScene::~RayScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

double RayScene::clearance(const Vector3& p_M, double max_m) const {
  RTCPointQuery q;
  q.x = static_cast<float>(p_M.x());
  q.y = static_cast<float>(p_M.y());
  q.z = static_cast<float>(p_M.z());
  q.radius = static_cast<float>(max_m);
  q.time = 0.0f;
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  PointQueryData data{this, &vertices_, &triangles_, static_cast<float>(max_m)};
  rtcPointQuery(scene_, &q, &ctx, nullptr, &data);
  return data.best;
}

}  // namespace flsim
