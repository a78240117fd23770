// RayScene: geometry ids, surface table, clearance queries and a ray cast on a scene built in
// code (a 2 m box on a seabed 10 m down).
#include "flsim/scene/ray_scene.h"

#include <embree3/rtcore.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "flsim/scene/scene.h"

namespace flsim {
namespace {

Scene boxScene() {
  Scene s;
  s.description.seabed.depth_m = 10.0;
  AssetSpec spec;
  spec.name = "box";
  spec.pose.z = -10.0;  // resting on the seabed: top at z = -8
  Material steel;
  steel.reflectivity = 0.9;
  steel.specular = 0.3;
  steel.roughness = 0.25;
  addAsset(s, spec, makeBoxMesh(2.0, 2.0, 2.0), steel);
  return s;
}

RTCRayHit castRay(const RayScene& rs, const Vector3& origin, const Vector3& dir) {
  RTCRayHit rh;
  rh.ray.org_x = float(origin.x()), rh.ray.org_y = float(origin.y()), rh.ray.org_z = float(origin.z());
  rh.ray.dir_x = float(dir.x()), rh.ray.dir_y = float(dir.y()), rh.ray.dir_z = float(dir.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.time = 0.0f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcIntersect1(rs.handle(), &ctx, &rh);
  return rh;
}

TEST(RayScene, SurfacesAndInstanceIds) {
  const Scene s = boxScene();
  ASSERT_EQ(s.assets.size(), 1u);
  EXPECT_NEAR(s.assets[0].footprint_m.x(), 2.0, 1e-9);
  const RayScene rs(s);
  ASSERT_EQ(rs.surfaces().size(), 2u);
  EXPECT_EQ(rs.assetCount(), 1u);
  EXPECT_EQ(rs.surface(0).instance_id, 1);  // seabed
  EXPECT_EQ(rs.surface(1).instance_id, 2);  // asset 0
  EXPECT_TRUE(rs.surface(0).textured);
  EXPECT_FALSE(rs.surface(1).textured);
  EXPECT_FLOAT_EQ(rs.surface(0).reflectivity, 0.3f);  // SeabedSpec default
  EXPECT_FLOAT_EQ(rs.surface(1).reflectivity, 0.9f);
  EXPECT_FLOAT_EQ(rs.surface(1).specular, 0.3f);
  EXPECT_NEAR(rs.surface(1).inv_two_s2, 1.0 / (2.0 * 0.25 * 0.25), 1e-4);
}

// Every asset is a geometry of its own, so a hit names the asset it struck: two boxes of
// different materials, side by side, each returns its own geometry, surface and instance id.
TEST(RayScene, EachAssetIsAGeometryOfItsOwn) {
  Scene s;
  s.description.seabed.depth_m = 10.0;
  Material steel, plastic;
  steel.reflectivity = 0.9;
  plastic.reflectivity = 0.4;
  AssetSpec a;
  a.name = "a";
  a.pose.x = -3.0, a.pose.z = -10.0;
  addAsset(s, a, makeBoxMesh(2.0, 2.0, 2.0), steel);
  AssetSpec b;
  b.name = "b";
  b.pose.x = 3.0, b.pose.z = -10.0;
  addAsset(s, b, makeBoxMesh(2.0, 2.0, 1.0), plastic);  // top at z = -9
  const RayScene rs(s);
  ASSERT_EQ(rs.assetCount(), 2u);
  ASSERT_EQ(rs.surfaces().size(), 3u);
  const RTCRayHit on_a = castRay(rs, Vector3(-3.2, 0.1, -5.0), Vector3(0.0, 0.0, -1.0));
  const RTCRayHit on_b = castRay(rs, Vector3(3.2, 0.1, -5.0), Vector3(0.0, 0.0, -1.0));
  const RTCRayHit between = castRay(rs, Vector3(0.0, 0.0, -5.0), Vector3(0.0, 0.0, -1.0));
  ASSERT_EQ(on_a.hit.geomID, 1u);
  ASSERT_EQ(on_b.hit.geomID, 2u);
  EXPECT_EQ(between.hit.geomID, 0u);  // the seabed
  EXPECT_NEAR(on_a.ray.tfar, 3.0, 1e-5);
  EXPECT_NEAR(on_b.ray.tfar, 4.0, 1e-5);
  EXPECT_EQ(rs.surface(on_a.hit.geomID).instance_id, 2);
  EXPECT_EQ(rs.surface(on_b.hit.geomID).instance_id, 3);
  EXPECT_FLOAT_EQ(rs.surface(on_a.hit.geomID).reflectivity, 0.9f);
  EXPECT_FLOAT_EQ(rs.surface(on_b.hit.geomID).reflectivity, 0.4f);
}

TEST(RayScene, ClearanceAboveBoxTop) {
  const RayScene rs(boxScene());
  EXPECT_NEAR(rs.clearance(Vector3(0.0, 0.0, -7.0), 50.0), 1.0, 1e-4);
  EXPECT_NEAR(rs.clearance(Vector3(0.3, -0.4, -7.5), 50.0), 0.5, 1e-4);
}

TEST(RayScene, ClearanceAboveSeabedFarFromBox) {
  const RayScene rs(boxScene());
  EXPECT_NEAR(rs.clearance(Vector3(40.0, -30.0, -7.0), 50.0), 3.0, 1e-4);
}

TEST(RayScene, ClearanceBesideBoxIsNearestSurface) {
  const RayScene rs(boxScene());
  // 0.5 m from the box side x = 1, 1.5 m above the seabed.
  EXPECT_NEAR(rs.clearance(Vector3(1.5, 0.0, -8.5), 50.0), 0.5, 1e-4);
  // Off the top corner edge: distance to the edge (x = 1, z = -8) is sqrt(0.5^2 + 0.5^2).
  EXPECT_NEAR(rs.clearance(Vector3(1.5, 0.0, -7.5), 50.0), std::sqrt(0.5), 1e-4);
}

TEST(RayScene, ClearanceIsCapped) {
  const RayScene rs(boxScene());
  EXPECT_NEAR(rs.clearance(Vector3(40.0, -30.0, -7.0), 2.0), 2.0, 1e-6);
}

TEST(RayScene, RayDownHitsBoxTop) {
  const RayScene rs(boxScene());
  const RTCRayHit rh = castRay(rs, Vector3(0.3, 0.2, -5.0), Vector3(0.0, 0.0, -1.0));
  EXPECT_EQ(rh.hit.geomID, 1u);
  EXPECT_NEAR(rh.ray.tfar, 3.0, 1e-5);
  // The geometric normal of the top face is vertical.
  const Vector3 ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  ASSERT_GT(ng.norm(), 0.0);
  EXPECT_NEAR(std::abs(ng.normalized().z()), 1.0, 1e-6);
}

TEST(RayScene, RayDownBesideBoxHitsSeabed) {
  const RayScene rs(boxScene());
  const RTCRayHit rh = castRay(rs, Vector3(5.0, 0.0, -5.0), Vector3(0.0, 0.0, -1.0));
  EXPECT_EQ(rh.hit.geomID, 0u);
  EXPECT_NEAR(rh.ray.tfar, 5.0, 1e-5);
}

TEST(RayScene, SlantRayHitsBoxSide) {
  const RayScene rs(boxScene());
  // From (-6, 0, -9) along +x: hits the side x = -1 after 5 m.
  const RTCRayHit rh = castRay(rs, Vector3(-6.0, 0.0, -9.0), Vector3(1.0, 0.0, 0.0));
  EXPECT_EQ(rh.hit.geomID, 1u);
  EXPECT_NEAR(rh.ray.tfar, 5.0, 1e-5);
}

TEST(RayScene, AssetPoseIsApplied) {
  Scene s;
  s.description.seabed.depth_m = 20.0;
  AssetSpec spec;
  spec.name = "moved";
  spec.pose.x = 10.0;
  spec.pose.y = -3.0;
  spec.pose.z = -20.0;
  spec.pose.yaw = kPi / 2;  // 4 m long in x becomes 4 m along y
  addAsset(s, spec, makeBoxMesh(4.0, 1.0, 1.0), Material{});
  const RayScene rs(s);
  // 1.8 m along +y from the centre is inside the turned box, so a ray down hits its top.
  const RTCRayHit in = castRay(rs, Vector3(10.0, -3.0 + 1.8, -10.0), Vector3(0.0, 0.0, -1.0));
  EXPECT_EQ(in.hit.geomID, 1u);
  EXPECT_NEAR(in.ray.tfar, 9.0, 1e-4);
  // 1.8 m along +x is outside it: the ray reaches the seabed.
  const RTCRayHit out = castRay(rs, Vector3(10.0 + 1.8, -3.0, -10.0), Vector3(0.0, 0.0, -1.0));
  EXPECT_EQ(out.hit.geomID, 0u);
  EXPECT_NEAR(out.ray.tfar, 10.0, 1e-4);
}

}  // namespace
}  // namespace flsim
