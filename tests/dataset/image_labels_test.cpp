// Label geometry: polygon clipping, the fan region, the clip-and-drop rule, OBB angles of assets
// at known relative yaws, place regions of known poses, empty labels when nothing is seen, and
// the PNG encoder's exactness.
#include "flsim/dataset/image_labels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "dataset_test_util.h"
#include "flsim/dataset/png_encoder.h"
#include "flsim/labels/obb_from_pixels.h"
#include "flsim/labels/place_region.h"
#include "flsim/scene/ray_scene.h"
#include "flsim/sonar/frame_io.h"
#include "flsim/sonar/renderer.h"

namespace flsim {
namespace {

using test::kDepth;

Polygon2 square(double x0, double y0, double side) {
  return {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
}

TEST(Clipping, ConvexPolygonsIntersectWithKnownAreas) {
  const Polygon2 a = square(0, 0, 2), b = square(1, 1, 2);
  EXPECT_NEAR(polygonArea(clipToConvex(a, b)), 1.0, 1e-12);
  Polygon2 b_cw(b.rbegin(), b.rend());  // the clip polygon's winding does not matter
  EXPECT_NEAR(polygonArea(clipToConvex(a, b_cw)), 1.0, 1e-12);
  EXPECT_NEAR(convexIou(a, b), 1.0 / 7.0, 1e-12);
  EXPECT_NEAR(convexIou(a, a), 1.0, 1e-12);
  EXPECT_EQ(convexIou(a, square(5, 5, 1)), 0.0);
  EXPECT_TRUE(clipToConvex(a, square(5, 5, 1)).empty());
  EXPECT_NEAR(polygonArea(clipToConvex(square(0.5, 0.5, 1), a)), 1.0, 1e-12);  // inside: unchanged
}

TEST(Clipping, FanPolygonIsTheFanSector) {
  const ProjectionModel m{SonarConfig{}};
  const Polygon2 fan = fanPolygon(m);
  // The pixel map is linear in (x, y) with determinant beta_u beta_v: area = beta_u beta_v R^2 FoV / 2.
  const double expected = m.beta_u * m.beta_v * m.max_range * m.max_range * m.half_fov;
  EXPECT_NEAR(polygonArea(fan) / expected, 1.0, 2e-3);
  for (const auto& p : fan) {
    EXPECT_GE(p.x(), -1e-9);
    EXPECT_LE(p.x(), m.width + 1e-9);
    EXPECT_GE(p.y(), -1e-9);
    EXPECT_LE(p.y(), m.height + 1e-9);
  }
}

// A 60 x 20 px box whose long axis lies on the fan's starboard edge, shifted outward by `shift`.
Obb boxOnTheFanEdge(const ProjectionModel& m, double shift) {
  const Vector2 apex = polarToPixel(m, 0.0, 0.0), end = polarToPixel(m, m.max_range, -m.half_fov);
  const Vector2 dir = (end - apex).normalized();
  Vector2 normal(-dir.y(), dir.x());
  const Vector2 mid = 0.5 * (apex + end);
  if (normal.dot(Vector2(m.width / 2, m.height / 2) - mid) > 0) normal = -normal;  // outward
  Obb b;
  b.center = mid + shift * normal;
  b.angle = std::atan2(dir.y(), dir.x());
  b.size = Vector2(60, 20);
  b.updateCorners();
  return b;
}

TEST(Clipping, BoxCutByTheFanEdgeIsClippedAndRefitted) {
  const ProjectionModel m{SonarConfig{}};
  const Polygon2 fan = fanPolygon(m);
  const ClippedBox half = clipBox(boxOnTheFanEdge(m, 0.0), fan, m.width, m.height, 0.3);
  ASSERT_TRUE(half.kept);
  EXPECT_NEAR(half.visible_fraction, 0.5, 1e-6);
  const Polygon2 rect(half.corners_px.begin(), half.corners_px.end());
  EXPECT_NEAR(polygonArea(rect), 600.0, 6.0);  // the inner 60 x 10 half
  for (const auto& c : half.corners_px) {
    // Every corner of the label rectangle lies in the fan (within float rounding of minAreaRect).
    const Polygon2 dot = square(c.x() - 0.01, c.y() - 0.01, 0.02);
    EXPECT_GT(polygonArea(clipToConvex(dot, fan)), 0.0) << c.transpose();
  }
  for (const auto& c : half.corners) {
    EXPECT_GE(c.x(), 0.0);
    EXPECT_LE(c.x(), 1.0);
    EXPECT_GE(c.y(), 0.0);
    EXPECT_LE(c.y(), 1.0);
  }
  // 4 px of 20 inside: 20 % left, below the 30 % rule -> dropped.
  const ClippedBox mostly_out = clipBox(boxOnTheFanEdge(m, 6.0), fan, m.width, m.height, 0.3);
  EXPECT_FALSE(mostly_out.kept);
  EXPECT_NEAR(mostly_out.visible_fraction, 0.2, 1e-6);
  // A box well inside keeps its exact corners.
  Obb inside;
  inside.center = Vector2(220, 300), inside.angle = 0.4, inside.size = Vector2(40, 12);
  inside.updateCorners();
  const ClippedBox kept = clipBox(inside, fan, m.width, m.height, 0.3);
  ASSERT_TRUE(kept.kept);
  EXPECT_EQ(kept.visible_fraction, 1.0);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(kept.corners_px[i], inside.corners[i]);
  EXPECT_DOUBLE_EQ(kept.corners[0].x(), inside.corners[0].x() / m.width);
}

// ---------------------------------------------------------------------------------------------
// Rendered frames

struct Rendered {
  SonarFrame frame;
  Isometry3 X_MS;
};

SonarConfig labelSonar() {
  SonarConfig c;  // full 440 x 512 fan for pixel-accurate boxes, fewer rays for speed
  c.num_beams = 256;
  c.elevation_rays = 32;
  return c;
}

Rendered renderFrom(const Scene& scene, const SonarConfig& sonar, double x, double y, double yaw) {
  const RayScene rays(scene);
  const SonarRenderer renderer(rays, sonar, scene.description.water, kDepth - 3.0);
  Pose3 v;
  v.x = x, v.y = y, v.z = -kDepth + 3.0, v.yaw = yaw;
  Rendered r;
  r.X_MS = v.toIsometry() * sonar.mountPose();
  renderer.render(r.X_MS, 1, 0, r.frame);
  return r;
}

std::vector<std::vector<double>> parseLines(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> v;
    double x;
    while (ls >> x) v.push_back(x);
    rows.push_back(v);
  }
  return rows;
}

LabelSpec spec5() {
  LabelSpec s;  // pose source, 5 px minimum (the tiny fan is 110 x 128)
  s.min_visible_pixels = 5;
  return s;
}

double moduloPi(double a) {
  while (a >= kPi / 2) a -= kPi;
  while (a < -kPi / 2) a += kPi;
  return a;
}

TEST(FrameLabels, AssetAtAKnownRelativeYawGivesTheKnownObbAngle) {
  const SonarConfig sonar = labelSonar();
  const ProjectionModel m(sonar);
  LabelSpec spec;
  for (double yaw_deg : {0.0, 30.0, -50.0, 80.0}) {
    const Scene scene = test::tinyScene(false, yaw_deg);
    const Rendered r = renderFrom(scene, sonar, -10.0, 0.0, 0.0);
    const FrameLabeler labeler(scene, sonar, spec);
    const ImageLabels labels = labeler.label(r.frame, r.X_MS);
    ASSERT_EQ(labels.objects, 1) << yaw_deg;
    // Expected: the image direction of the asset's x axis by finite differences of the
    // projection (independent of projectObb's Jacobian).
    const Isometry3 X_SA = r.X_MS.inverse() * scene.assets[0].pose();
    const Vector3 p = X_SA.translation(), ax = X_SA.linear().col(0);
    const Vector2 d = projectPoint(m, p + 0.01 * ax) - projectPoint(m, p - 0.01 * ax);
    const double expected = moduloPi(std::atan2(d.y(), d.x()));
    const auto rows = parseLines(labeler.yoloText(labels));
    ASSERT_EQ(rows.size(), 1u);
    ASSERT_EQ(rows[0].size(), 9u);
    EXPECT_EQ(rows[0][0], 0.0);
    const Vector2 c0(rows[0][1] * m.width, rows[0][2] * m.height), c1(rows[0][3] * m.width, rows[0][4] * m.height);
    const double written = moduloPi(std::atan2(c0.y() - c1.y(), c0.x() - c1.x()));
    EXPECT_LT(std::abs(moduloPi(written - expected)), degToRad(0.5))
        << yaw_deg << ": " << radToDeg(written) << " vs " << radToDeg(expected);
    // The box side along the asset's x axis is the smallest that encloses the four projected
    // footprint corners (projectObb's size rule), and at least the projected x extent.
    const Vector2 e1 = (c0 - c1).normalized();
    const Vector2 centre = projectPoint(m, p);
    const Vector2 fp = scene.assets[0].footprint_m;
    double half = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Vector3 corner((k & 1 ? 0.5 : -0.5) * fp.x(), (k & 2 ? 0.5 : -0.5) * fp.y(), 0.0);
      half = std::max(half, std::abs((projectPoint(m, X_SA * corner) - centre).dot(e1)));
    }
    EXPECT_NEAR((c0 - c1).norm(), 2.0 * half, 0.02 * (c0 - c1).norm()) << yaw_deg;
    EXPECT_GE((c0 - c1).norm(), 0.98 * fp.x() * d.norm() / 0.02) << yaw_deg;
    // The pixel box sees the same asset: its centre lies within the pose box grown by the
    // elevation offset (the echo comes from the box top, nearer than its base).
    const AssetLabel& l = labels.assets[0];
    ASSERT_TRUE(l.obb_pixels.has_value());
    EXPECT_LT((l.obb_pixels->center - l.obb_pose.center).norm(), 40.0) << yaw_deg;
    EXPECT_GT(*l.iou, 0.2) << yaw_deg;
  }
}

// An asset with an echo but its box mostly outside the fan (here: the frame's pixels labelled
// as if the sonar had turned 80 degrees, so the pose box falls past the fan's edge) gets no
// label line, and the image says so: the dataset drops it rather than train the echo as
// background.
TEST(FrameLabels, VisibleAssetWithoutALabelLineIsFlagged) {
  const SonarConfig sonar = labelSonar();
  const Scene scene = test::tinyScene(false, 0.0);
  const Rendered r = renderFrom(scene, sonar, -10.0, 0.0, 0.0);
  const FrameLabeler labeler(scene, sonar, spec5());
  const ImageLabels seen = labeler.label(r.frame, r.X_MS);
  ASSERT_EQ(seen.objects, 1);
  EXPECT_FALSE(seen.unlabelledVisible());
  const Isometry3 turned = r.X_MS * Eigen::AngleAxisd(degToRad(80.0), Vector3::UnitZ());
  const ImageLabels off = labeler.label(r.frame, turned);
  ASSERT_TRUE(off.assets[0].visible);
  EXPECT_EQ(off.assets[0].status, LabelStatus::kClippedAway);
  EXPECT_EQ(off.objects, 0);
  EXPECT_TRUE(off.unlabelledVisible());
}

TEST(FrameLabels, OnePassPixelBoxesEqualObbFromPixels) {
  const SonarConfig sonar = labelSonar();
  const Scene scene = test::tinyScene(true, 30.0);
  long compared = 0;
  for (double x : {-12.0, -8.0, 18.0, 24.0})
    for (double yaw : {-0.3, 0.0, 0.4}) {
      const Rendered r = renderFrom(scene, sonar, x, 0.5 * x, x < 0 ? yaw : kPi + yaw);
      const PixelBoxes b = pixelBoxes(r.frame, scene.assets.size(), 5);
      const std::vector<long> counts = assetPixelCounts(r.frame, scene.assets.size());
      EXPECT_EQ(b.pixels, counts);
      for (size_t j = 0; j < scene.assets.size(); ++j) {
        const auto ref = obbFromPixels(r.frame, assetInstance(j), 5);
        ASSERT_EQ(ref.has_value(), b.obbs[j].has_value()) << x << " " << yaw << " " << j;
        if (!ref) continue;
        ++compared;
        // Same rectangle: compare corner sets (the corner order may start elsewhere).
        for (const auto& c : b.obbs[j]->corners) {
          double best = 1e9;
          for (const auto& d : ref->corners) best = std::min(best, (c - d).norm());
          EXPECT_LT(best, 1e-3) << x << " " << yaw << " " << j;
        }
        EXPECT_NEAR(b.obbs[j]->size.prod(), ref->size.prod(), 1e-3 * ref->size.prod());
      }
    }
  EXPECT_GE(compared, 8);
}

TEST(FrameLabels, KnownPosesGiveKnownRegions) {
  const SonarConfig sonar = test::tinySonar();
  const Scene scene = test::tinyScene(false, 30.0);
  const FrameLabeler labeler(scene, sonar, spec5());
  const double psi = degToRad(30.0);
  // Sonar 10 m from the box on its +x, +y, -x, -y sides, facing it: classes 1, 2, 3, 4.
  for (int side = 0; side < 4; ++side) {
    const double dir = psi + side * kPi / 2;
    const Rendered r = renderFrom(scene, sonar, 10.0 * std::cos(dir), 10.0 * std::sin(dir), dir + kPi);
    const ImageLabels labels = labeler.label(r.frame, r.X_MS);
    EXPECT_TRUE(labels.any_visible) << side;
    EXPECT_EQ(labels.region_class, regionClassId(0, side)) << side;
    static const char* kSides[4] = {"px", "py", "nx", "ny"};
    EXPECT_EQ(labeler.regionClasses()[size_t(labels.region_class)].substr(3), std::string("box_") + kSides[side]);
  }
}

TEST(FrameLabels, NoAssetSeenGivesEmptyLabelsAndTheNoneClass) {
  const SonarConfig sonar = test::tinySonar();
  const Scene scene = test::tinyScene(false);
  const FrameLabeler labeler(scene, sonar, spec5());
  const Rendered r = renderFrom(scene, sonar, -10.0, 0.0, kPi);  // facing away
  const ImageLabels labels = labeler.label(r.frame, r.X_MS);
  EXPECT_FALSE(labels.any_visible);
  EXPECT_EQ(labels.objects, 0);
  EXPECT_EQ(labels.region_class, kNoneClass);
  EXPECT_EQ(labeler.yoloText(labels), "");
  EXPECT_EQ(labeler.dotaText(labels), "");
  EXPECT_EQ(labels.assets[0].status, LabelStatus::kTooFewPixels);
}

TEST(FrameLabels, PixelSourceAndDotaText) {
  const SonarConfig sonar = labelSonar();
  const Scene scene = test::tinyScene(false, 30.0);
  LabelSpec spec;
  spec.obb_source = ObbSource::kPixels;
  const FrameLabeler labeler(scene, sonar, spec);
  const Rendered r = renderFrom(scene, sonar, -10.0, 0.0, 0.0);
  const ImageLabels labels = labeler.label(r.frame, r.X_MS);
  ASSERT_EQ(labels.objects, 1);
  const auto rows = parseLines(labeler.yoloText(labels));
  ASSERT_EQ(rows.size(), 1u);
  const auto& px = labels.assets[0].pixel_box->corners;
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(rows[0][1 + 2 * i], px[i].x(), 1e-6);
    EXPECT_NEAR(rows[0][2 + 2 * i], px[i].y(), 1e-6);
  }
  // DOTA: pixel corners, class name, difficult flag (0: not truncated).
  std::istringstream dota(labeler.dotaText(labels));
  double v[8];
  std::string name;
  int difficult = -1;
  for (double& x : v) dota >> x;
  dota >> name >> difficult;
  EXPECT_EQ(name, "box");
  EXPECT_EQ(difficult, 0);
  EXPECT_NEAR(v[0], px[0].x() * 440.0, 0.01);
  EXPECT_NEAR(v[7], px[3].y() * 512.0, 0.01);
}

TEST(PngEncoder, DecodesToTheSamePixels) {
  cv::Mat img(37, 53, CV_8UC1);
  cv::randu(img, 0, 256);
  for (int x = 0; x < 53; ++x) img.at<uint8_t>(5, x) = uint8_t(x * 4);  // a smooth row
  for (int level : {0, 1, 6})
    for (bool rle : {true, false}) {
      const std::string png = encodeGrayPng(img.data, img.cols, img.rows, int(img.step), PngOptions{level, rle});
      const cv::Mat back =
          cv::imdecode(cv::Mat(1, int(png.size()), CV_8UC1, const_cast<char*>(png.data())), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(back.type(), CV_8UC1);
      ASSERT_EQ(back.size(), img.size());
      EXPECT_EQ(cv::countNonZero(back != img), 0) << level << rle;
    }
  // A rendered fan: same pixels, and within 15 % of OpenCV's (adaptive filter) file size.
  const Rendered r = renderFrom(test::tinyScene(false), labelSonar(), -10.0, 0.0, 0.0);
  const cv::Mat fan = fanImage(r.frame);
  const std::string ours = encodeGrayPng(fan.data, fan.cols, fan.rows, int(fan.step), PngOptions{});
  const std::string theirs = encodePng(fan, PngOptions{});
  const cv::Mat back =
      cv::imdecode(cv::Mat(1, int(ours.size()), CV_8UC1, const_cast<char*>(ours.data())), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::countNonZero(back != fan), 0);
  EXPECT_LT(double(ours.size()), 1.15 * double(theirs.size()));
}

}  // namespace
}  // namespace flsim
