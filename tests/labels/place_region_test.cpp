#include "flsim/labels/place_region.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace flsim {
namespace {

Isometry3 assetAt(double x, double y, double yaw_deg) {
  Pose3 p;
  p.x = x, p.y = y, p.yaw = degToRad(yaw_deg);
  return p.toIsometry();
}

Scene sceneWithAssets(int n) {
  Scene s;
  for (int j = 0; j < n; ++j) {
    AssetSpec spec;
    spec.name = "a" + std::to_string(j);
    spec.pose.x = 50.0 * j;
    addAsset(s, spec, makeBoxMesh(2, 2, 2), Material{});
  }
  return s;
}

TEST(PlaceRegion, QuadrantsFaceTheAssetSides) {
  const Isometry3 A = assetAt(5, -3, 0);
  EXPECT_EQ(placeRegion(Vector3(15, -3, 2), A), 0);  // in front of +x
  EXPECT_EQ(placeRegion(Vector3(5, 7, 2), A), 1);    // +y side
  EXPECT_EQ(placeRegion(Vector3(-5, -3, 2), A), 2);  // -x side
  EXPECT_EQ(placeRegion(Vector3(5, -13, 2), A), 3);  // -y side
  // Boundaries: theta* = 45 deg starts region 1; just below it is region 0.
  EXPECT_EQ(placeRegion2(5 + 10, -3 + 10.0001, A), 1);
  EXPECT_EQ(placeRegion2(5 + 10, -3 + 9.9999, A), 0);
  // theta* just below -45 deg is region 3; -180 deg is region 2.
  EXPECT_EQ(placeRegion2(5 + 10, -3 - 10.0001, A), 3);
  EXPECT_EQ(placeRegion2(5 - 10, -3 - 1e-9, A), 2);
}

TEST(PlaceRegion, FollowsTheAssetYaw) {
  const Isometry3 A = assetAt(0, 0, 90);  // asset x axis points to map +y
  EXPECT_EQ(placeRegion2(0, 10, A), 0);
  EXPECT_EQ(placeRegion2(-10, 0, A), 1);
  EXPECT_EQ(placeRegion2(0, -10, A), 2);
  EXPECT_EQ(placeRegion2(10, 0, A), 3);
  EXPECT_EQ(placeRegion(Vector3(10, 0, -5), A), placeRegion2(10, 0, A));
}

TEST(PlaceRegion, MembershipNeedsRange) {
  const Isometry3 A = assetAt(0, 0, 0);
  EXPECT_TRUE(inRegion(19.9, 0, A, 0, 20.0));
  EXPECT_FALSE(inRegion(20.1, 0, A, 0, 20.0));
  EXPECT_FALSE(inRegion(10, 0, A, 1, 20.0));
}

TEST(RegionClasses, IdsAndSortedNamesAgree) {
  for (int n : {4, 30}) {
    const Scene s = sceneWithAssets(n);
    const auto names = regionClassNames(s);
    ASSERT_EQ(int(names.size()), numRegionClasses(size_t(n)));
    auto sorted = names;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, names) << "Ultralytics' alphabetical class order must be the id order";
    EXPECT_EQ(names[0].substr(names[0].find('_')), "_none");
    EXPECT_NE(names[size_t(regionClassId(2, 3))].find("a2_ny"), std::string::npos);
  }
  EXPECT_EQ(regionClassId(0, 0), 1);
  EXPECT_EQ(regionClassId(3, 2), 15);
  EXPECT_EQ(regionClassAsset(15), 3u);
  EXPECT_EQ(regionClassRegion(15), 2);
}

TEST(RegionClasses, FrameRulePicksTheAssetWithMostPixels) {
  const Scene s = sceneWithAssets(3);  // assets at x = 0, 50, 100
  Pose3 sonar;
  sonar.x = 40;  // 40 m from asset 0 (beyond 20 m), 10 m in front of asset 1's -x side
  const Isometry3 X_MS = sonar.toIsometry();
  EXPECT_EQ(regionClassOfFrame(s, X_MS, {0, 0, 0}, 10, 20.0), kNoneClass);
  EXPECT_EQ(regionClassOfFrame(s, X_MS, {0, 500, 0}, 10, 20.0), regionClassId(1, 2));
  EXPECT_EQ(regionClassOfFrame(s, X_MS, {0, 5, 0}, 10, 20.0), kNoneClass) << "below the pixel threshold";
  EXPECT_EQ(regionClassOfFrame(s, X_MS, {900, 500, 0}, 10, 20.0), regionClassId(1, 2))
      << "asset 0 has more pixels but its origin is beyond max range";
  sonar.x = 25;  // 25 m from both 0 and 1? no: asset 0 at 25 m, asset 1 at 25 m -> both beyond 20
  EXPECT_EQ(regionClassOfFrame(s, sonar.toIsometry(), {900, 500, 0}, 10, 30.0), regionClassId(0, 0));
}

}  // namespace
}  // namespace flsim
