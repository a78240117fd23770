// The FLS projection model (Eq. 1-4 with DESIGN.md's corrections) and projectObb.
#include "flsim/sonar/projection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace flsim {
namespace {

const SonarConfig kGemini{};

// A pose in the map frame (x, y, z, yaw in degrees).
Isometry3 pose(double x, double y, double z, double yaw_deg, double pitch_deg = 0.0) {
  Pose3 p;
  p.x = x, p.y = y, p.z = z, p.yaw = degToRad(yaw_deg), p.pitch = degToRad(pitch_deg);
  return p.toIsometry();
}

TEST(ProjectionModel, BetasFromEq4) {
  const ProjectionModel m(kGemini);
  EXPECT_NEAR(m.beta_u, 440.0 / (2.0 * 20.0 * std::sin(degToRad(60.0))), 1e-12);
  EXPECT_NEAR(m.beta_v, 512.0 / 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.width, 440.0);
  EXPECT_DOUBLE_EQ(m.height, 512.0);
  EXPECT_DOUBLE_EQ(m.max_range, 20.0);
  EXPECT_NEAR(m.half_fov, degToRad(60.0), 1e-12);
  EXPECT_NEAR(m.half_aperture, degToRad(10.0), 1e-12);
}

TEST(Projection, PointStraightAhead) {
  const ProjectionModel m(kGemini);
  const Vector2 uv = projectPoint(m, Vector3(10.0, 0.0, 0.0));
  EXPECT_NEAR(uv.x(), 220.0, 1e-9);
  EXPECT_NEAR(uv.y(), 256.0, 1e-9);
  // The fan's apex is the bottom centre, the far edge the top.
  EXPECT_NEAR(projectPoint(m, Vector3(20.0, 0.0, 0.0)).y(), 0.0, 1e-9);
  EXPECT_NEAR(polarToPixel(m, 0.0, 0.0).y(), 512.0, 1e-9);
}

TEST(Projection, StarboardIsOnTheRight) {
  const ProjectionModel m(kGemini);
  const double th = degToRad(20.0);
  const Vector2 uv = projectPoint(m, Vector3(10.0 * std::cos(th), -10.0 * std::sin(th), 0.0));  // y < 0
  EXPECT_GT(uv.x(), 220.0);
  EXPECT_NEAR(uv.x(), 220.0 + m.beta_u * 10.0 * std::sin(th), 1e-9);
  EXPECT_NEAR(uv.y(), m.beta_v * (20.0 - 10.0 * std::cos(th)), 1e-9);
  // ~ (263.4, 271.4) px: concrete numbers for the lead's sanity.
  EXPECT_NEAR(uv.x(), 263.44, 0.01);
  EXPECT_NEAR(uv.y(), 271.44, 0.01);
  // Port lands on the left, mirror-symmetric.
  const Vector2 port = projectPoint(m, Vector3(10.0 * std::cos(th), 10.0 * std::sin(th), 0.0));
  EXPECT_LT(port.x(), 220.0);
  EXPECT_NEAR(port.x() - 220.0, 220.0 - uv.x(), 1e-9);
}

TEST(Projection, FanEdgesReachImageCorners) {
  // At R_max and theta = +-FoV/2 the fan touches the image's left and right edges.
  const ProjectionModel m(kGemini);
  EXPECT_NEAR(polarToPixel(m, 20.0, -m.half_fov).x(), 440.0, 1e-9);
  EXPECT_NEAR(polarToPixel(m, 20.0, m.half_fov).x(), 0.0, 1e-9);
}

TEST(Projection, SphericalRoundTrip) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> c(-30.0, 30.0);
  for (int i = 0; i < 1000; ++i) {
    const Vector3 p(c(rng), c(rng), c(rng));
    const Spherical s = toSpherical(p);
    EXPECT_NEAR((fromSpherical(s) - p).norm(), 0.0, 1e-9);
    EXPECT_NEAR(s.range, p.norm(), 1e-12);
    EXPECT_NEAR(s.azimuth, std::atan2(p.y(), p.x()), 1e-12);  // port positive
  }
  // Known values: Eq. 2 corrected (theta = atan2(y, x)).
  const Spherical s = toSpherical(Vector3(1.0, 1.0, std::sqrt(2.0)));
  EXPECT_NEAR(s.range, 2.0, 1e-12);
  EXPECT_NEAR(s.azimuth, kPi / 4, 1e-12);
  EXPECT_NEAR(s.elevation, kPi / 4, 1e-12);
}

TEST(Projection, PixelRoundTrip) {
  const ProjectionModel m(kGemini);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> r(0.2, 20.0), th(-m.half_fov, m.half_fov);
  std::uniform_real_distribution<double> u(0.0, 440.0), v(0.0, 512.0);
  for (int i = 0; i < 1000; ++i) {
    const double R = r(rng), theta = th(rng);
    const Spherical s = pixelToPolar(m, polarToPixel(m, R, theta));
    EXPECT_NEAR(s.range, R, 1e-9);
    EXPECT_NEAR(s.azimuth, theta, 1e-9);
    // And from any pixel back to the same pixel.
    const Vector2 uv(u(rng), v(rng));
    const Spherical q = pixelToPolar(m, uv);
    EXPECT_NEAR((polarToPixel(m, q.range, q.azimuth) - uv).norm(), 0.0, 1e-9);
  }
}

TEST(Projection, ProjectPointMatchesPolarToPixel) {
  const ProjectionModel m(kGemini);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> c(-20.0, 20.0);
  for (int i = 0; i < 500; ++i) {
    const Vector3 p(c(rng), c(rng), c(rng));
    const Spherical s = toSpherical(p);
    EXPECT_NEAR((projectPoint(m, p) - polarToPixel(m, s.range, s.azimuth)).norm(), 0.0, 1e-9);
  }
}

TEST(Projection, ElevationIsLost) {
  const ProjectionModel m(kGemini);
  const double R = 12.0, theta = degToRad(-33.0);
  const Vector2 ref = polarToPixel(m, R, theta);
  for (double phi_deg : {-10.0, -5.0, -0.1, 0.0, 3.0, 9.9, 45.0}) {
    const Vector3 p = fromSpherical({R, theta, degToRad(phi_deg)});
    EXPECT_NEAR((projectPoint(m, p) - ref).norm(), 0.0, 1e-9) << phi_deg;
  }
}

TEST(Projection, InViewEdges) {
  const ProjectionModel m(kGemini);
  const double h = m.half_fov, a = m.half_aperture;
  EXPECT_TRUE(inView(m, {10.0, h - 1e-6, 0.0}));
  EXPECT_TRUE(inView(m, {10.0, -(h - 1e-6), 0.0}));
  EXPECT_FALSE(inView(m, {10.0, h + 1e-6, 0.0}));
  EXPECT_FALSE(inView(m, {10.0, -(h + 1e-6), 0.0}));
  EXPECT_TRUE(inView(m, {20.0, 0.0, 0.0}));
  EXPECT_FALSE(inView(m, {20.0 + 1e-6, 0.0, 0.0}));
  EXPECT_TRUE(inView(m, {0.2, 0.0, 0.0}));
  EXPECT_FALSE(inView(m, {0.2 - 1e-6, 0.0, 0.0}));
  EXPECT_FALSE(inView(m, {0.1, 0.0, 0.0}));
  EXPECT_TRUE(inView(m, {10.0, 0.0, a - 1e-6}));
  EXPECT_TRUE(inView(m, {10.0, 0.0, -(a - 1e-6)}));
  EXPECT_FALSE(inView(m, {10.0, 0.0, a + 1e-6}));
  EXPECT_FALSE(inView(m, {10.0, 0.0, -(a + 1e-6)}));
  // inFan ignores the elevation.
  EXPECT_TRUE(inFan(m, 10.0, 0.0));
  EXPECT_FALSE(inFan(m, 10.0, h + 1e-6));
  EXPECT_FALSE(inFan(m, 25.0, 0.0));
}

TEST(Projection, SquarePixelsReduceToPaperEq3) {
  // FoV 60 deg, W = H = 440, R_max = 20: beta_u = 440 / (2 * 20 * 0.5) = 22 = H / R_max, so
  // H = beta_u R_max and the model is Eq. 3 with one beta (and starboard on the right).
  SonarConfig c;
  c.horizontal_fov_rad = degToRad(60.0);
  c.image_width_px = 440;
  c.image_height_px = 440;
  c.validate();
  const ProjectionModel m(c);
  ASSERT_NEAR(m.beta_u, 22.0, 1e-12);
  ASSERT_NEAR(m.beta_v, 22.0, 1e-12);
  const double beta = 22.0, W = 440.0, R_max = 20.0;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> c3(-15.0, 15.0);
  for (int i = 0; i < 500; ++i) {
    const Vector3 p(std::abs(c3(rng)) + 0.5, c3(rng), c3(rng));
    const double phi = std::atan2(p.z(), std::hypot(p.x(), p.y()));
    const Vector2 uv = projectPoint(m, p);
    EXPECT_NEAR(uv.x(), W / 2 - beta * p.y() / std::cos(phi), 1e-9);
    EXPECT_NEAR(uv.y(), beta * (R_max - p.x() / std::cos(phi)), 1e-9);
  }
}

TEST(Projection, JacobianMatchesFiniteDifferences) {
  const ProjectionModel m(kGemini);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> c(-15.0, 15.0);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Vector3 p(c(rng), c(rng), c(rng));
    if (std::hypot(p.x(), p.y()) < 0.5) continue;
    const Eigen::Matrix<double, 2, 3> J = projectionJacobian(m, p);
    for (int k = 0; k < 3; ++k) {
      Vector3 dp = Vector3::Zero();
      dp[k] = h;
      const Vector2 fd = (projectPoint(m, p + dp) - projectPoint(m, p - dp)) / (2 * h);
      EXPECT_NEAR(J(0, k), fd.x(), 1e-6 * (1.0 + std::abs(fd.x()))) << "p = " << p.transpose() << " k = " << k;
      EXPECT_NEAR(J(1, k), fd.y(), 1e-6 * (1.0 + std::abs(fd.y()))) << "p = " << p.transpose() << " k = " << k;
    }
  }
}

TEST(Projection, JacobianKnownValueOnBoresight) {
  // At (10, 0, 0): du/dy = -beta_u, dv/dx = -beta_v, and nothing else.
  const ProjectionModel m(kGemini);
  const Eigen::Matrix<double, 2, 3> J = projectionJacobian(m, Vector3(10.0, 0.0, 0.0));
  EXPECT_NEAR(J(0, 1), -m.beta_u, 1e-12);
  EXPECT_NEAR(J(1, 0), -m.beta_v, 1e-12);
  EXPECT_NEAR(J(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(J(1, 1), 0.0, 1e-12);
  EXPECT_NEAR(J(0, 2), 0.0, 1e-12);
  EXPECT_NEAR(J(1, 2), 0.0, 1e-12);
}

// A level sonar at (3, -2, -20) looking along yaw 30 deg, and an asset 10 m ahead on its boresight.
const Isometry3 kSonar = pose(3.0, -2.0, -20.0, 30.0);
Isometry3 assetAhead(double range, double relative_yaw_deg, double bearing_deg = 0.0) {
  const double a = degToRad(30.0 + bearing_deg);
  return pose(3.0 + range * std::cos(a), -2.0 + range * std::sin(a), -20.0, 30.0 + relative_yaw_deg);
}

TEST(ProjectObb, AlignedWithBoresightIsVertical) {
  const ProjectionModel m(kGemini);
  const Obb o = projectObb(kSonar, assetAhead(10.0, 0.0), Vector2(4.0, 2.0), m);
  EXPECT_NEAR(std::abs(o.angle), kPi / 2, 1e-9);
  EXPECT_GE(o.angle, -kPi / 2);
  EXPECT_LT(o.angle, kPi / 2);
  EXPECT_NEAR(o.center.x(), 220.0, 1e-9);
  EXPECT_NEAR(o.center.y(), 256.0, 1e-9);
  EXPECT_TRUE(o.in_view);
  EXPECT_NEAR(o.centre_polar.range, 10.0, 1e-9);
  EXPECT_NEAR(o.centre_polar.azimuth, 0.0, 1e-9);
  // x along range: w = Lx beta_v, h = Ly beta_u.
  EXPECT_NEAR(o.size.x(), 4.0 * m.beta_v, 1e-9);
  EXPECT_NEAR(o.size.y(), 2.0 * m.beta_u, 1e-9);
}

TEST(ProjectObb, YawedNinetyIsHorizontal) {
  const ProjectionModel m(kGemini);
  const Obb o = projectObb(kSonar, assetAhead(10.0, 90.0), Vector2(4.0, 2.0), m);
  EXPECT_NEAR(o.angle, 0.0, 1e-9);
  EXPECT_NEAR(o.center.x(), 220.0, 1e-9);
  EXPECT_NEAR(o.center.y(), 256.0, 1e-9);
  // x across range now: w = Lx beta_u, h = Ly beta_v.
  EXPECT_NEAR(o.size.x(), 4.0 * m.beta_u, 1e-9);
  EXPECT_NEAR(o.size.y(), 2.0 * m.beta_v, 1e-9);
}

TEST(ProjectObb, OffAxisCentreAndRadialDirection) {
  // An asset 12 m away, 20 deg to starboard, with its x axis pointing radially away from the
  // sonar: the box centre is the projected origin and its axis follows the radial image line.
  const ProjectionModel m(kGemini);
  const double th = degToRad(-20.0);
  const Obb o = projectObb(kSonar, assetAhead(12.0, -20.0, -20.0), Vector2(3.0, 1.0), m);
  const Vector2 expected = polarToPixel(m, 12.0, th);
  EXPECT_NEAR((o.center - expected).norm(), 0.0, 1e-9);
  EXPECT_GT(o.center.x(), 220.0);
  const double radial = std::atan2(-m.beta_v * std::cos(th), -m.beta_u * std::sin(th));
  EXPECT_LT(std::abs(std::sin(o.angle - radial)), 1e-9);
  EXPECT_TRUE(o.in_view);
}

TEST(ProjectObb, CornersFormARectangleAroundTheCentre) {
  const ProjectionModel m(kGemini);
  SonarConfig c;
  // A tilted sonar (the real mount) and an asset at an odd pose below it.
  const Isometry3 X_MS = pose(-10.0, -4.0, -26.0, 20.0) * c.mountPose();
  const Isometry3 X_MA = pose(0.0, 0.0, -30.0, 57.0);
  const Obb o = projectObb(X_MS, X_MA, Vector2(5.0, 2.5), m);
  const auto& k = o.corners;
  const Vector2 mean = (k[0] + k[1] + k[2] + k[3]) / 4.0;
  EXPECT_NEAR((mean - o.center).norm(), 0.0, 1e-9);
  EXPECT_NEAR((k[0] - k[2]).norm(), (k[1] - k[3]).norm(), 1e-9);  // equal diagonals
  for (int i = 0; i < 4; ++i) {
    const Vector2 a = k[(i + 1) % 4] - k[i], b = k[(i + 2) % 4] - k[(i + 1) % 4];
    EXPECT_NEAR(a.dot(b), 0.0, 1e-6 * a.norm() * b.norm()) << i;  // perpendicular sides
  }
  // Side lengths are the size, the first side along the angle.
  const double s01 = (k[0] - k[1]).norm(), s12 = (k[1] - k[2]).norm();
  EXPECT_NEAR(std::max(s01, s12), std::max(o.size.x(), o.size.y()), 1e-9);
  EXPECT_NEAR(std::min(s01, s12), std::min(o.size.x(), o.size.y()), 1e-9);
  const Vector2 side = k[0] - k[1];
  EXPECT_LT(std::abs(std::sin(std::atan2(side.y(), side.x()) - o.angle)), 1e-9);
  EXPECT_NEAR(side.norm(), o.size.x(), 1e-9);
  EXPECT_GT(o.size.x(), 0.0);
  EXPECT_GT(o.size.y(), 0.0);
}

TEST(ProjectObb, HalfTurnGivesSameBox) {
  const ProjectionModel m(kGemini);
  SonarConfig c;
  const Isometry3 X_MS = pose(-10.0, -4.0, -26.0, 20.0) * c.mountPose();
  for (double yaw : {0.0, 20.0, 57.0, 91.0, -135.0}) {
    const Obb a = projectObb(X_MS, pose(0.5, 0.3, -30.0, yaw), Vector2(5.0, 2.5), m);
    const Obb b = projectObb(X_MS, pose(0.5, 0.3, -30.0, yaw + 180.0), Vector2(5.0, 2.5), m);
    EXPECT_LT(std::abs(std::sin(a.angle - b.angle)), 1e-9) << yaw;
    EXPECT_NEAR((a.center - b.center).norm(), 0.0, 1e-9) << yaw;
    EXPECT_NEAR((a.size - b.size).norm(), 0.0, 1e-9) << yaw;
    EXPECT_GE(a.angle, -kPi / 2);
    EXPECT_LT(a.angle, kPi / 2);
  }
}

TEST(ProjectObb, OutOfViewIsFlagged) {
  const ProjectionModel m(kGemini);
  EXPECT_FALSE(projectObb(kSonar, assetAhead(25.0, 0.0), Vector2(4.0, 2.0), m).in_view);
  EXPECT_FALSE(projectObb(kSonar, assetAhead(10.0, 0.0, 70.0), Vector2(4.0, 2.0), m).in_view);
  EXPECT_TRUE(projectObb(kSonar, assetAhead(10.0, 0.0, 50.0), Vector2(4.0, 2.0), m).in_view);
}

}  // namespace
}  // namespace flsim
