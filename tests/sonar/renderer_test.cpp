// Renderer properties on tiny scenes built in code: geometry lands where the projection model
// puts it, shadows fall behind objects, losses behave, speckle is tied to the scatterer, and
// the output does not depend on the thread count.
#include "flsim/sonar/renderer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <numeric>
#include <utility>

#include "flsim/sonar/frame_io.h"
#include "flsim/sonar/validate_projection.h"
#include "flsim/util/error.h"
#include "flsim/util/fast_math.h"
#include "flsim/util/staged_output.h"

namespace flsim {
namespace {

constexpr double kDepth = 10.0;

// Flat seabed at -10 m and, optionally, a 1 x 1 x 2 m box (asset 0) at (x, y).
Scene testScene(bool with_box, double box_x = 10.0, double box_y = 0.0) {
  Scene s;
  s.description.seabed.depth_m = kDepth;
  s.description.seabed.roughness = 0.0;
  if (with_box) {
    AssetSpec spec;
    spec.name = "box";
    spec.pose.x = box_x;
    spec.pose.y = box_y;
    spec.pose.z = -kDepth;
    addAsset(s, spec, makeBoxMesh(1.0, 1.0, 2.0), Material{0.9, 0.0, 0.3});
  }
  return s;
}

// A level vehicle at 3 m altitude at the origin facing +x; the default mount tilts 10 deg down.
Isometry3 sonarPose(const SonarConfig& c, double x = 0.0, double y = 0.0) {
  Pose3 vehicle;
  vehicle.x = x;
  vehicle.y = y;
  vehicle.z = -kDepth + 3.0;
  return vehicle.toIsometry() * c.mountPose();
}

SonarConfig quietConfig() {
  SonarConfig c;
  c.imaging.speckle = SpeckleModel::kOff;
  c.imaging.noise = false;
  return c;
}

// Over the seabed's polar cells in ranges [r0, r1] of beams [b0, b1) (all beams if b1 < 0).
double meanSeabedIntensity(const SonarFrame& f, double r0, double r1, double res, int b0 = 0, int b1 = -1) {
  double sum = 0.0;
  long n = 0;
  for (int b = b0; b < (b1 < 0 ? f.beams : b1); ++b)
    for (int k = int(r0 / res); k < int(r1 / res); ++k)
      if (f.polar_instance[f.polarIndex(b, k)] == kSeabedInstance) sum += f.polar[f.polarIndex(b, k)], ++n;
  return n ? sum / n : 0.0;
}

TEST(FastMath, Log2AccurateToOneHundredThousandth) {
  double worst = 0.0;
  for (float x = 1e-20f; x < 1e20f; x *= 1.37f)
    worst = std::max(worst, std::abs(double(fastLog2(x)) - std::log2(double(x))));
  for (uint32_t bits = 0x3f800000U; bits < 0x40000000U; bits += 97) {  // densely over one octave
    float x;
    std::memcpy(&x, &bits, sizeof x);
    worst = std::max(worst, std::abs(double(fastLog2(x)) - std::log2(double(x))));
  }
  EXPECT_LT(worst, 1e-5);
  for (int k = -100; k <= 100; ++k) EXPECT_EQ(fastLog2(std::ldexp(1.0f, k)), float(k));
}

TEST(FastMath, ExponentialVariatesHaveUnitMeanAndVariance) {
  double s = 0.0, s2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double e = exponentialFromBits(streamBits(12345u, uint32_t(i)));
    s += e, s2 += e * e;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.03);
}

TEST(Renderer, AssetAppearsWhereTheProjectionPutsIt) {
  // The renderer and the projection model agree on small spheres across the whole fan.
  ProjectionValidationOptions opt;
  opt.ranges = 4;
  opt.azimuths = 5;
  const ProjectionValidation v = validateProjection(SonarConfig{}, opt);
  EXPECT_EQ(v.missed, 0);
  EXPECT_LE(v.median_error_px, 0.5);
  EXPECT_LE(v.max_error_px, 1.5);
}

// A target too small for any ray is reported missed, without an error of its own, and the
// summary ranks only the targets seen.
TEST(Renderer, AProjectionTargetNoRayHitsIsMissed) {
  ProjectionValidationOptions opt;
  opt.ranges = 1;
  opt.azimuths = 2;
  opt.sphere_radius_m = 1e-4;  // 0.2 mm across, between rays 5 mm apart
  const ProjectionValidation v = validateProjection(SonarConfig{}, opt);
  ASSERT_EQ(v.targets.size(), 2u);
  EXPECT_EQ(v.missed, 2);
  for (const auto& t : v.targets) {
    EXPECT_EQ(t.pixels, 0);
    EXPECT_FALSE(t.seen());
    EXPECT_TRUE(std::isnan(t.error_px));
  }
  EXPECT_TRUE(std::isnan(v.median_error_px));
  EXPECT_TRUE(std::isnan(v.max_error_px));
  opt.sphere_radius_m = 0.0;
  EXPECT_THROW(validateProjection(SonarConfig{}, opt), Error);
}

// Also with sub-beam rays whose packets start mid sub-beam (10 x 3), and with a rolled mount: the
// rays' directions are formed per packet from the sub-beams' bearings, the rays' elevations and
// the sonar's attitude.
TEST(Renderer, BoxEchoLiesWhereItsCornersProject) {
  const Scene scene = testScene(true, 10.0, -3.6);  // ~20 deg to starboard
  const RayScene rays(scene);
  struct Case {
    int elevation, subbeam;
    double roll_deg;
  };
  for (const Case& k : {Case{64, 1, 0.0}, Case{10, 3, 0.0}, Case{64, 1, 8.0}}) {
    SCOPED_TRACE(std::to_string(k.elevation) + " x " + std::to_string(k.subbeam) + ", roll " +
                 std::to_string(k.roll_deg));
    SonarConfig c = quietConfig();
    c.elevation_rays = k.elevation;
    c.subbeam_rays = k.subbeam;
    c.mount_roll_rad = degToRad(k.roll_deg);
    const SonarRenderer r(rays, c, scene.description.water, kDepth);
    SonarFrame f;
    const Isometry3 X_MS = sonarPose(c);
    r.render(X_MS, 1, 0, f);
    // The pixel box spanned by the projections of the 1 x 1 x 2 m box's eight corners (the echo
    // comes from all heights of the box, and each height has its own slant range), widened by
    // the azimuth beam blur (1 deg at ~10.6 m = 2.3 px) and a range cell.
    const ProjectionModel& m = r.projection();
    const Isometry3 X_SM = X_MS.inverse();
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    for (int i = 0; i < 8; ++i) {
      const Vector3 p_M(10.0 + ((i & 1) ? 0.5 : -0.5), -3.6 + ((i & 2) ? 0.5 : -0.5), -kDepth + ((i & 4) ? 2.0 : 0.0));
      const Vector2 uv = projectPoint(m, X_SM * p_M);
      u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x()), v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
    }
    EXPECT_GT(u0, c.image_width_px / 2.0) << "starboard is on the right";
    const double margin = 3.5;
    long n = 0, outside = 0;
    double su = 0.0, sv = 0.0;
    for (int v = 0; v < f.height; ++v)
      for (int u = 0; u < f.width; ++u)
        if (f.fan_instance[size_t(v) * f.width + u] == assetInstance(0)) {
          const double cu = u + 0.5, cv = v + 0.5;
          su += cu, sv += cv, ++n;
          outside += cu < u0 - margin || cu > u1 + margin || cv < v0 - margin || cv > v1 + margin;
        }
    ASSERT_GT(n, 50);
    EXPECT_EQ(outside, 0);
    EXPECT_GT(su / n, u0);
    EXPECT_LT(su / n, u1);
    EXPECT_GT(sv / n, v0);
    EXPECT_LT(sv / n, v1);
  }
}

TEST(Renderer, ShadowFallsBehindTheAsset) {
  const Scene scene = testScene(true, 10.0, 0.0);
  const RayScene rays(scene);
  const SonarConfig c = quietConfig();
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame f;
  r.render(sonarPose(c), 1, 0, f);
  const double res = c.range_resolution_m;
  const int centre = c.num_beams / 2;  // straight ahead, through the box
  const int side = centre + int(degToRad(30.0) / (c.horizontal_fov_rad / c.num_beams));  // 30 deg to port
  auto seabedBins = [&](int beam, double r0, double r1) {
    int n = 0;
    for (int k = int(r0 / res); k < int(r1 / res); ++k) n += f.polar_instance[f.polarIndex(beam, k)] == kSeabedInstance;
    return n;
  };
  // Box top 2 m, sonar 3 m up: the shadow of the 10 m box reaches 30 m, beyond max range.
  EXPECT_EQ(seabedBins(centre, 11.5, 19.5), 0);
  EXPECT_GT(seabedBins(side, 11.5, 19.5), int(0.9 * 8.0 / res));
  // And the box itself is there, in front of the shadow.
  int box = 0;
  for (int k = int(9.0 / res); k < int(11.0 / res); ++k)
    box += f.polar_instance[f.polarIndex(centre, k)] == assetInstance(0);
  EXPECT_GT(box, 3);
}

// Each asset keeps its own id through the frame: two boxes 10 m ahead, one 2.5 m to starboard
// (y < 0) and one 2.5 m to port, are in the starboard and port beams of the polar ground truth and
// on the right and left of the fan's, each with its own id and nowhere the other's.
TEST(Renderer, TwoAssetsKeepTheirOwnIdsOnTheirOwnSides) {
  Scene scene;
  scene.description.seabed.depth_m = kDepth;
  scene.description.seabed.roughness = 0.0;
  for (const double y : {-2.5, 2.5}) {
    AssetSpec spec;
    spec.name = y < 0 ? "starboard" : "port";
    spec.pose.x = 10.0, spec.pose.y = y, spec.pose.z = -kDepth;
    addAsset(scene, spec, makeBoxMesh(1.0, 1.0, 2.0), Material{0.9, 0.0, 0.3});
  }
  const RayScene rays(scene);
  const SonarConfig c = quietConfig();
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame f;
  r.render(sonarPose(c), 1, 0, f);
  // Beams ascend in bearing, starboard (negative) first; the fan has starboard on the right.
  long polar_side[2][2] = {{0, 0}, {0, 0}};  // [asset][port half]
  for (int b = 0; b < f.beams; ++b)
    for (int k = 0; k < f.bins; ++k)
      for (int j = 0; j < 2; ++j)
        polar_side[j][b >= f.beams / 2] += f.polar_instance[f.polarIndex(b, k)] == assetInstance(j);
  long fan_side[2][2] = {{0, 0}, {0, 0}};  // [asset][left half]
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u)
      for (int j = 0; j < 2; ++j)
        fan_side[j][u < f.width / 2] += f.fan_instance[size_t(v) * f.width + u] == assetInstance(j);
  EXPECT_GT(polar_side[0][0], 20);
  EXPECT_EQ(polar_side[0][1], 0);
  EXPECT_GT(polar_side[1][1], 20);
  EXPECT_EQ(polar_side[1][0], 0);
  EXPECT_GT(fan_side[0][0], 20);
  EXPECT_EQ(fan_side[0][1], 0);
  EXPECT_GT(fan_side[1][1], 20);
  EXPECT_EQ(fan_side[1][0], 0);
  // Mirror images of each other: about as many pixels each.
  EXPECT_NEAR(double(fan_side[0][0]) / double(fan_side[1][1]), 1.0, 0.2);
}

// A frame that asks for every output of a render: the range maps too.
SonarFrame fullFrame() {
  SonarFrame f;
  f.with_ranges = true;
  return f;
}

// Every output array of two frames is the same, bit for bit.
::testing::AssertionResult sameFrame(const SonarFrame& a, const SonarFrame& b) {
  if (a.ranges_formed != b.ranges_formed) return ::testing::AssertionFailure() << "only one has its range maps";
  const char* differs = a.polar != b.polar                     ? "polar"
                        : a.polar_u8 != b.polar_u8             ? "polar_u8"
                        : a.polar_instance != b.polar_instance ? "polar_instance"
                        : a.polar_range != b.polar_range       ? "polar_range"
                        : a.fan != b.fan                       ? "fan"
                        : a.fan_instance != b.fan_instance     ? "fan_instance"
                        : a.fan_range != b.fan_range           ? "fan_range"
                                                               : nullptr;
  if (differs) return ::testing::AssertionFailure() << differs << " differs";
  return ::testing::AssertionSuccess();
}

TEST(Renderer, SameOutputForAnyThreadCount) {
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  const SonarConfig c;  // speckle and noise on
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame one = fullFrame(), two = fullFrame();
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    r.render(sonarPose(c), 42, 7, one);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    r.render(sonarPose(c), 42, 7, two);
  }
  ASSERT_TRUE(one.ranges_formed);
  EXPECT_TRUE(sameFrame(one, two));
  Isometry3 elsewhere = sonarPose(c);
  elsewhere.translation().x() += 3.0;
  // More threads than cores too: the sectors' stages are shared out and taken over differently
  // every time, and a reused frame is rendered over another pose's frame.
  for (const int threads : {3, 5}) {
    SCOPED_TRACE(threads);
    tbb::task_arena arena(threads);
    SonarFrame f = fullFrame();
    for (int round = 0; round < 4; ++round) {
      arena.execute([&] {
        r.render(elsewhere, 42, 7, f);
        r.render(sonarPose(c), 42, 7, f);
      });
      ASSERT_TRUE(sameFrame(f, one)) << "round " << round;
    }
  }
  // Each stage of a sector as soon as the sectors it declares it reads are through the stage
  // before, over another pose's frame: a stage reading more than it declares would read stale
  // rows, and the frame would differ.
  SonarFrame eager = fullFrame();
  r.render(elsewhere, 42, 7, eager);
  StagePipeline::setEagerScheduleForTesting(true);
  r.render(sonarPose(c), 42, 7, eager);
  StagePipeline::setEagerScheduleForTesting(false);
  EXPECT_TRUE(sameFrame(eager, one));
  SonarFrame other_seed = fullFrame();
  r.render(sonarPose(c), 43, 7, other_seed);
  EXPECT_NE(one.polar, other_seed.polar);
  SonarFrame copy = other_seed;  // a copy is a frame like any other
  r.render(sonarPose(c), 42, 7, copy);
  EXPECT_TRUE(sameFrame(copy, one));
}

TEST(Renderer, TheRangeMapsAreFormedOnRequest) {
  // Without the request a render leaves the range maps empty and forms every other output as it
  // would with them; with it, each cell's and pixel's range is that of the return whose id it
  // holds.
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  const SonarConfig c;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame plain, full = fullFrame();
  r.render(sonarPose(c), 3, 0, plain);
  r.render(sonarPose(c), 3, 0, full);
  EXPECT_TRUE(plain.polar_range.empty());
  EXPECT_TRUE(plain.fan_range.empty());
  EXPECT_FALSE(plain.ranges_formed);
  EXPECT_EQ(plain.polar, full.polar);
  EXPECT_EQ(plain.polar_u8, full.polar_u8);
  EXPECT_EQ(plain.polar_instance, full.polar_instance);
  EXPECT_EQ(plain.fan, full.fan);
  EXPECT_EQ(plain.fan_instance, full.fan_instance);
  ASSERT_TRUE(full.ranges_formed);
  ASSERT_EQ(full.polar_range.size(), full.polar.size());
  ASSERT_EQ(full.fan_range.size(), full.fan.size());
  // A return's echo spreads over its footprint (at most max_footprint_m), so the strongest in a
  // cell lies within that (and half a bin) of the cell's centre.
  long asset_cells = 0;
  for (int b = 0; b < full.beams; ++b)
    for (int k = 0; k < full.bins; ++k) {
      const size_t i = full.polarIndex(b, k);
      if (full.polar_instance[i] == kNoEcho) {
        ASSERT_EQ(full.polar_range[i], 0.0f) << b << "," << k;
        continue;
      }
      ASSERT_GE(full.polar_range[i], c.min_range_m) << b << "," << k;
      ASSERT_LT(full.polar_range[i], c.max_range_m) << b << "," << k;
      ASSERT_NEAR(full.polar_range[i], (k + 0.5) * c.range_resolution_m,
                  c.imaging.max_footprint_m + c.range_resolution_m)
          << b << "," << k;
      asset_cells += full.polar_instance[i] >= assetInstance(0);
    }
  EXPECT_GT(asset_cells, 50);
  long asset_pixels = 0;
  for (size_t p = 0; p < full.fan.size(); ++p) {
    const float range = full.fan_range[p];
    if (full.fan_instance[p] == kNoEcho) {
      ASSERT_EQ(range, 0.0f) << p;
      continue;
    }
    ASSERT_GE(range, c.min_range_m) << p;
    ASSERT_LT(range, c.max_range_m) << p;
    // Likewise in a pixel (whose own extent is < 0.1 m).
    const Spherical at = pixelToPolar(
        r.projection(), Vector2(double(p % size_t(full.width)) + 0.5, double(p / size_t(full.width)) + 0.5));
    ASSERT_NEAR(range, at.range, c.imaging.max_footprint_m + 0.1) << p;
    asset_pixels += full.fan_instance[p] >= assetInstance(0);
  }
  EXPECT_GT(asset_pixels, 50);
  // A frame's files hold the range maps: writing a frame rendered without them is an error.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "flsim_no_range_maps";
  std::filesystem::remove_all(dir);
  {
    StagedOutput out(dir);
    EXPECT_THROW(writeFrameFiles(plain, out), Error);
  }
  EXPECT_FALSE(std::filesystem::exists(dir));
  // A frame that had them and no longer asks for them is left without them; one whose maps a
  // caller emptied while asking for them gets them back whole.
  SonarFrame was_full = full;
  was_full.with_ranges = false;
  r.render(sonarPose(c), 3, 0, was_full);
  EXPECT_TRUE(was_full.polar_range.empty());
  EXPECT_TRUE(was_full.fan_range.empty());
  SonarFrame emptied = full;
  emptied.polar_range.clear();
  emptied.fan_range.resize(7);
  r.render(sonarPose(c), 3, 0, emptied);
  EXPECT_TRUE(sameFrame(emptied, full));
}

TEST(Renderer, AFrameReusedForAnotherFanIsZeroOutsideIt) {
  // A render leaves the pixels outside its fan alone when the frame says they are 0 for that
  // fan; a frame rendered with a wider fan holds echo there, which a narrower one must clear.
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  SonarConfig wide;
  SonarConfig narrow;
  narrow.horizontal_fov_rad = degToRad(90.0);
  const SonarRenderer rw(rays, wide, scene.description.water, kDepth);
  const SonarRenderer rn(rays, narrow, scene.description.water, kDepth);
  SonarFrame reused = fullFrame(), fresh = fullFrame();
  rw.render(sonarPose(wide), 5, 1, reused);
  rn.render(sonarPose(narrow), 5, 1, reused);
  rn.render(sonarPose(narrow), 5, 1, fresh);
  EXPECT_EQ(reused.fan, fresh.fan);
  EXPECT_EQ(reused.fan_instance, fresh.fan_instance);
  EXPECT_EQ(reused.fan_range, fresh.fan_range);
  const ProjectionModel model(narrow);
  long outside = 0;
  for (int v = 0; v < fresh.height; ++v)
    for (int u = 0; u < fresh.width; ++u) {
      const Spherical p = pixelToPolar(model, Vector2(u + 0.5, v + 0.5));
      if (inFan(model, p.range, p.azimuth)) continue;
      const size_t i = size_t(v) * size_t(fresh.width) + size_t(u);
      ASSERT_EQ(reused.fan[i], 0) << u << "," << v;
      ASSERT_EQ(reused.fan_instance[i], 0) << u << "," << v;
      ASSERT_EQ(reused.fan_range[i], 0.0f) << u << "," << v;
      ++outside;
    }
  EXPECT_GT(outside, long(fresh.width) * fresh.height / 3);
  // And back: the wide fan again, as from a fresh frame.
  SonarFrame wide_fresh = fullFrame();
  rw.render(sonarPose(wide), 5, 1, reused);
  rw.render(sonarPose(wide), 5, 1, wide_fresh);
  EXPECT_TRUE(sameFrame(reused, wide_fresh));
}

TEST(Renderer, AFrameWrittenByOthersOrSizedForAnotherSonarRendersAsAFreshOne) {
  // A render clears only the bins the frame's last render left an echo in; a frame whose polar
  // arrays something else wrote (and said so), or that was sized for another sonar, must still
  // come out as a fresh frame does.
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  const SonarConfig c;
  SonarConfig coarse = c;
  coarse.range_resolution_m *= 2.0;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  const SonarRenderer r_coarse(rays, coarse, scene.description.water, kDepth);
  Pose3 vehicle;
  vehicle.z = -kDepth + 3.0;
  const Isometry3 X = vehicle.toIsometry() * c.mountPose();
  SonarFrame fresh = fullFrame(), f = fullFrame();
  r.render(X, 4, 0, fresh);
  // The echo reaches the last bin in some beams: the deposits that end there store lane by lane.
  EXPECT_TRUE(std::count(fresh.echo_hi.begin(), fresh.echo_hi.end(), fresh.bins) > 0);

  r.render(X, 4, 0, f);
  std::fill(f.polar_instance.begin(), f.polar_instance.end(), uint16_t(7));
  std::fill(f.polar_range.begin(), f.polar_range.end(), 3.0f);
  std::fill(f.echo.begin(), f.echo.end(), 1.0f);
  f.polar_rows_known = false;
  r.render(X, 4, 0, f);
  EXPECT_TRUE(sameFrame(f, fresh));

  // Fine to coarse (the last render's echo extents reach past the new rows' end) and back.
  SonarFrame fresh_coarse = fullFrame();
  r_coarse.render(X, 4, 0, fresh_coarse);
  r_coarse.render(X, 4, 0, f);
  EXPECT_EQ(f.bins, coarse.numRangeBins());
  EXPECT_TRUE(sameFrame(f, fresh_coarse));
  r.render(X, 4, 0, f);
  EXPECT_TRUE(sameFrame(f, fresh));
}

TEST(Renderer, AReusedFrameEqualsAFreshOne) {
  // A render skips what the frame's last render left known to be 0 (the empty water before the
  // first echo differs from pose to pose): every output must still be what a fresh frame gets.
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  const SonarConfig c;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  const auto at = [&](double altitude, double yaw_deg) {
    Pose3 vehicle;
    vehicle.z = -kDepth + altitude;
    vehicle.yaw = degToRad(yaw_deg);
    return vehicle.toIsometry() * c.mountPose();
  };
  const std::vector<Isometry3> poses = {at(3.0, 0.0), at(8.0, 0.0), at(1.5, 20.0), at(8.0, 60.0), at(3.0, 0.0)};
  SonarFrame reused = fullFrame();
  for (size_t i = 0; i < poses.size(); ++i) {
    SonarFrame fresh = fullFrame();
    r.render(poses[i], 9, i, reused);
    r.render(poses[i], 9, i, fresh);
    EXPECT_TRUE(sameFrame(reused, fresh)) << i;
  }
  // The same with the range maps asked for and not, in turn: when they start again, the frame's
  // knowledge of where its rows and fan are 0 (from renders that did not form them) must hold
  // for them too.
  for (size_t i = 0; i < poses.size(); ++i) {
    SonarFrame fresh;
    fresh.with_ranges = reused.with_ranges = i % 2 == 1;
    r.render(poses[i], 9, i, reused);
    r.render(poses[i], 9, i, fresh);
    EXPECT_TRUE(sameFrame(reused, fresh)) << i;
    EXPECT_EQ(reused.polar_range.size(), i % 2 == 1 ? reused.polar.size() : 0u) << i;
    EXPECT_EQ(reused.fan_range.size(), i % 2 == 1 ? reused.fan.size() : 0u) << i;
  }
  // The poses differ in where the water is empty, so the skips change from frame to frame.
  SonarFrame high, low;
  r.render(poses[1], 9, 1, high);
  r.render(poses[2], 9, 2, low);
  const auto emptyBins = [](const SonarFrame& f) {
    long n = 0;
    for (size_t b = 0; b < f.echo_lo.size(); ++b) n += std::min(f.echo_lo[b], f.bins);
    return n;
  };
  EXPECT_GT(emptyBins(high), emptyBins(low) + long(c.num_beams) * 20);
}

TEST(Renderer, StageTimesAddUpWithinTheFrameAndChangeNothing) {
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  const SonarConfig c;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame plain, timed;
  r.render(sonarPose(c), 42, 7, plain);
  r.render(sonarPose(c), 42, 7, timed);  // sized: what follows is the stages alone
  SonarRenderer::StageTimes times;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 3; ++i) r.render(sonarPose(c), 42, 7, timed, &times);  // times add up
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(times.form_s, 0.0);
  EXPECT_GT(times.leak_s, 0.0);
  EXPECT_GT(times.gather_s, 0.0);
  const double sum = times.form_s + times.leak_s + times.gather_s;
  EXPECT_LE(sum, wall);  // each stage timed once, within the renders
  EXPECT_EQ(timed.polar, plain.polar);
  EXPECT_EQ(timed.fan, plain.fan);
  EXPECT_EQ(timed.fan_instance, plain.fan_instance);
}

TEST(Renderer, LinearCompressionEqualsItsGammaTable) {
  // Gamma 1 is computed in arithmetic, any other gamma through the table: a gamma a hair
  // above 1 gives the same table, so both ways must give the same display values.
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  SonarConfig c;
  SonarFrame linear, table;
  SonarRenderer(rays, c, scene.description.water, kDepth).render(sonarPose(c), 3, 1, linear);
  c.imaging.gamma = std::nextafter(1.0, 2.0);
  SonarRenderer(rays, c, scene.description.water, kDepth).render(sonarPose(c), 3, 1, table);
  EXPECT_EQ(linear.polar_u8, table.polar_u8);
  long levels = 0;  // the frame spans the scale, so the comparison covers it
  for (int v = 0; v < 256; ++v) levels += std::count(linear.polar_u8.begin(), linear.polar_u8.end(), uint8_t(v)) > 0;
  EXPECT_GT(levels, 200);
}

TEST(Renderer, AzimuthLeakageIsTheMainLobePlusTheSideLobeFloor) {
  // Without noise and TVG, each polar cell is its own definition applied to the accumulated
  // echo: a Gaussian main lobe over the neighbouring beams plus the side-lobe floor over
  // +-sidelobe_beams. The renderer skips the bins it knows to be empty (f.echo_lo / echo_hi);
  // the frame must be empty there, and equal to the definition everywhere.
  const Scene scene = testScene(true);
  const RayScene rays(scene);
  SonarConfig c = quietConfig();
  c.imaging.tvg = false;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame f;
  r.render(sonarPose(c), 1, 0, f);
  const int B = f.beams, n = f.bins, S = c.imaging.sidelobe_beams;
  const std::vector<double>& bearings = r.bearings();
  const double sigma = c.imaging.azimuth_beamwidth_rad / 2.35482 / ((bearings.back() - bearings.front()) / (B - 1));
  const int K = int(std::ceil(3.0 * sigma));
  std::vector<double> kernel;
  for (int d = -K; d <= K; ++d) kernel.push_back(std::exp(-0.5 * d * d / (sigma * sigma)));
  const double total = std::accumulate(kernel.begin(), kernel.end(), 0.0);
  for (double& w : kernel) w /= total;
  const double floor_w = std::pow(10.0, c.imaging.sidelobe_db / 10.0) * kernel[size_t(K)];
  ASSERT_EQ(f.echo_lo.size(), size_t(B));
  long empty = 0;
  for (int b = 0; b < B; ++b)
    for (int k = 0; k < n; ++k)
      if (k < f.echo_lo[size_t(b)] || k >= f.echo_hi[size_t(b)]) {
        ASSERT_EQ(f.echo[f.polarIndex(b, k)], 0.0f) << b << "," << k;
        ++empty;
      }
  EXPECT_GT(empty, long(B) * n / 3);  // the water column before the seabed's first return
  const double max_echo = *std::max_element(f.echo.begin(), f.echo.end());
  const int first_bin = int(std::ceil(c.min_range_m / c.range_resolution_m - 0.5));
  long checked = 0;
  for (int b = 0; b < B; ++b)
    for (int k = first_bin; k < n; ++k) {
      double main = 0.0, window = 0.0;
      for (int d = -K; d <= K; ++d)
        if (b + d >= 0 && b + d < B) main += kernel[size_t(d + K)] * f.echo[f.polarIndex(b + d, k)];
      for (int d = -S; d <= S; ++d)
        if (b + d >= 0 && b + d < B) window += f.echo[f.polarIndex(b + d, k)];
      const double expected = main + floor_w * window;
      // The floor's window is a running sum: it keeps rounding residue of the echo that left it.
      ASSERT_NEAR(f.polar[f.polarIndex(b, k)], expected, 1e-4 * expected + 1e-5 * floor_w * max_echo) << b << "," << k;
      checked += expected > 0.0;
    }
  EXPECT_GT(checked, long(B) * n / 4);
}

TEST(Renderer, IntensityFallsWithRangeWithoutTvg) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  SonarConfig c = quietConfig();
  c.imaging.tvg = false;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame f;
  r.render(sonarPose(c), 1, 0, f);
  const double res = c.range_resolution_m;
  const double near = meanSeabedIntensity(f, 10.0, 12.0, res), mid = meanSeabedIntensity(f, 14.0, 16.0, res),
               far = meanSeabedIntensity(f, 18.0, 19.9, res);
  ASSERT_GT(far, 0.0);
  EXPECT_GT(near, 2.0 * mid);
  EXPECT_GT(mid, 1.5 * far);
  // With TVG the fall is largely compensated (the grazing-angle term remains).
  c.imaging.tvg = true;
  const SonarRenderer rt(rays, c, scene.description.water, kDepth);
  rt.render(sonarPose(c), 1, 0, f);
  const double ratio_tvg = meanSeabedIntensity(f, 10.0, 12.0, res) / meanSeabedIntensity(f, 18.0, 19.9, res);
  EXPECT_LT(ratio_tvg, near / far / 10.0);
}

TEST(Renderer, SpeckleIsTiedToTheScatterer) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  SonarConfig c;
  c.imaging.noise = false;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame a, b;
  r.render(sonarPose(c), 5, 0, a);
  r.render(sonarPose(c), 5, 1, b);
  EXPECT_EQ(a.polar, b.polar) << "static scene, static sonar: the speckle stays put";
  c.imaging.speckle_mode = SpeckleMode::kFrame;
  const SonarRenderer rf(rays, c, scene.description.water, kDepth);
  rf.render(sonarPose(c), 5, 0, a);
  rf.render(sonarPose(c), 5, 1, b);
  EXPECT_NE(a.polar, b.polar) << "per-frame speckle changes every frame";
}

// Speckle / mean intensity over a homogeneous band of seabed (13-15 m, beams 100-399), from a
// frame with speckle and the same frame without: {mean, std / mean}.
std::pair<double, double> speckleStatistics(SpeckleModel model) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  SonarConfig c;
  c.imaging.speckle = model;
  c.imaging.noise = false;
  c.imaging.azimuth_leakage = false;  // leakage averages neighbouring beams
  c.imaging.tvg = false;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame f, plain;
  r.render(sonarPose(c), 9, 0, f);
  c.imaging.speckle = SpeckleModel::kOff;
  const SonarRenderer rp(rays, c, scene.description.water, kDepth);
  rp.render(sonarPose(c), 9, 0, plain);
  double s = 0.0, s2 = 0.0;
  long n = 0;
  for (int b = 100; b < 400; ++b)
    for (int k = int(13.0 / c.range_resolution_m); k < int(15.0 / c.range_resolution_m); ++k) {
      const double p = plain.polar[f.polarIndex(b, k)];
      if (p <= 0.0) continue;
      const double x = f.polar[f.polarIndex(b, k)] / p;
      s += x, s2 += x * x, ++n;
    }
  EXPECT_GT(n, 1000);
  const double mean = s / n;
  return {mean, std::sqrt(s2 / n - mean * mean) / mean};
}

TEST(Renderer, ExponentialSpeckleHasUnitContrast) {
  const auto [mean, contrast] = speckleStatistics(SpeckleModel::kExponential);
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_NEAR(contrast, 1.0, 0.1);
}

// Unit-mean Rayleigh: std / mean = sqrt(4 / pi - 1) = 0.523.
TEST(Renderer, RayleighSpeckleHasRayleighContrast) {
  const auto [mean, contrast] = speckleStatistics(SpeckleModel::kRayleigh);
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_NEAR(contrast, std::sqrt(4.0 / kPi - 1.0), 0.05);
}

// The seabed's mean intensity in band [r0, r1] over that in [r2, r3] (in beams [b0, b1), all if
// b1 < 0), of the frame with the imaging option `set` applies and of the one without it: each
// switch's effect on how the seabed's echo varies with range, divided by the same without it
// (so what does not change, the other stages, cancels).
double effectOnRangeFall(const std::function<void(SonarImaging&)>& set, double r0, double r1, double r2, double r3,
                         int b0 = 0, int b1 = -1) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  double ratio[2];
  for (int with = 0; with < 2; ++with) {
    SonarConfig c = quietConfig();
    c.imaging.azimuth_leakage = false;
    if (with) set(c.imaging);
    const SonarRenderer r(rays, c, scene.description.water, kDepth);
    SonarFrame f;
    r.render(sonarPose(c), 1, 0, f);
    const double res = c.range_resolution_m;
    ratio[with] = meanSeabedIntensity(f, r0, r1, res, b0, b1) / meanSeabedIntensity(f, r2, r3, res, b0, b1);
  }
  return ratio[1] / ratio[0];
}

// The sonar is 3 m above a flat seabed: a ray meets it at range R at cos i = 3 / R, so without
// the incidence term the near seabed loses R_far / R_near against the far.
TEST(Renderer, WithoutIncidenceTheSeabedLosesItsCosine) {
  const double effect = effectOnRangeFall([](SonarImaging& g) { g.incidence = false; }, 10.5, 11.0, 18.5, 19.0);
  EXPECT_NEAR(effect, 10.75 / 18.75, 0.03 * 10.75 / 18.75);
}

// Without two-way spreading and absorption, the near seabed loses (R_far / R_near)^2 times
// 10^(2 alpha (R_far - R_near) / 10) against the far.
TEST(Renderer, WithoutSpreadingLossTheSeabedLosesItsRangeFall) {
  const Scene scene = testScene(false);
  const double alpha = scene.description.water.absorptionDbPerM(SonarConfig{}.frequency_hz, kDepth);
  const double expected = 1.0 / (std::pow(18.75 / 10.75, 2.0) * std::pow(10.0, 2.0 * alpha * (18.75 - 10.75) / 10.0));
  const double effect = effectOnRangeFall([](SonarImaging& g) { g.spreading_loss = false; }, 10.5, 11.0, 18.5, 19.0);
  EXPECT_NEAR(effect, expected, 0.04 * expected);
}

// With a 10 deg tilt the seabed at 17.3 m lies on the boresight and at 9.5 m 8.4 deg below it,
// near the aperture's lower edge (10 deg), where the two-way pattern is sinc^4 (the one-way
// sinc^2, -3 dB at the edge, squared): without it the near seabed gains the inverse of that
// against the far. In the beams within 2 deg of the boresight (off it, the seabed lies at other
// elevations of the beam).
TEST(Renderer, WithoutTheElevationPatternTheApertureEdgeBrightens) {
  const double tilt = degToRad(10.0), half = degToRad(10.0);
  const auto twoWay = [&](double R) {
    const double phi = tilt - std::asin(3.0 / R);
    const double x = kPi * 0.44295 * phi / half;  // sinc^2(0.44295) = 1/2: -3 dB at the edge
    return std::pow(std::sin(x) / x, 4.0);
  };
  const double expected = twoWay(17.3) / twoWay(9.5);
  const int centre = SonarConfig{}.num_beams / 2, reach = 9;  // 120 deg / 512 beams: 9 beams to 2 deg
  const double effect = effectOnRangeFall([](SonarImaging& g) { g.elevation_pattern = false; }, 9.3, 9.7, 17.1, 17.5,
                                          centre - reach, centre + reach);
  EXPECT_GT(expected, 2.0);
  EXPECT_NEAR(effect, expected, 0.04 * expected);
}

// Receiver noise is exponential intensity of mean noise_db: in the empty water before the seabed
// (nearer than the aperture's lower edge meets it, 8.8 m), with TVG off, the frame holds just
// that; without noise, nothing.
TEST(Renderer, ReceiverNoiseHasItsMeanInTheEmptyWater) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  SonarConfig c = quietConfig();
  c.imaging.azimuth_leakage = false;
  c.imaging.tvg = false;
  for (const bool noise : {true, false}) {
    c.imaging.noise = noise;
    const SonarRenderer r(rays, c, scene.description.water, kDepth);
    SonarFrame f;
    r.render(sonarPose(c), 1, 3, f);
    double sum = 0.0, largest = 0.0;
    long n = 0, echoes = 0;
    for (int b = 0; b < f.beams; ++b)
      for (int k = int(1.0 / c.range_resolution_m); k < int(6.0 / c.range_resolution_m); ++k) {
        const double p = f.polar[f.polarIndex(b, k)];
        sum += p, largest = std::max(largest, p), ++n;
        echoes += f.polar_instance[f.polarIndex(b, k)] != kNoEcho;
      }
    EXPECT_EQ(echoes, 0);
    if (noise)
      EXPECT_NEAR(sum / n, std::pow(10.0, c.imaging.noise_db / 10.0), 0.02 * std::pow(10.0, c.imaging.noise_db / 10.0));
    else
      EXPECT_EQ(largest, 0.0);
  }
}

TEST(Renderer, FootprintSpreadingRemovesRangeStripes) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  SonarConfig c = quietConfig();
  c.elevation_rays = 16;  // few rays: a grazed seabed is sampled sparsely in range
  auto emptyBins = [&](bool spreading) {
    c.imaging.footprint_spreading = spreading;
    const SonarRenderer r(rays, c, scene.description.water, kDepth);
    SonarFrame f;
    r.render(sonarPose(c), 1, 0, f);
    int empty = 0;
    const int beam = c.num_beams / 2;
    for (int k = int(12.0 / c.range_resolution_m); k < int(19.0 / c.range_resolution_m); ++k)
      empty += f.polar_instance[f.polarIndex(beam, k)] == kNoEcho;
    return empty;
  };
  EXPECT_GT(emptyBins(false), 50);
  EXPECT_EQ(emptyBins(true), 0);
}

TEST(Renderer, NothingBelowMinimumRange) {
  const Scene scene = testScene(true, 1.0, 0.0);
  const RayScene rays(scene);
  SonarConfig c;
  c.min_range_m = 2.0;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  SonarFrame f;
  r.render(sonarPose(c), 1, 0, f);
  for (int b = 0; b < f.beams; ++b)
    for (int k = 0; (k + 0.5) * c.range_resolution_m < 2.0; ++k) ASSERT_EQ(f.polar[f.polarIndex(b, k)], 0.0f);
}

TEST(Renderer, CastOnlyCastsEveryRayOfTheFrame) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  const SonarConfig c;
  const SonarRenderer r(rays, c, scene.description.water, kDepth);
  // Level sonar 3 m above the seabed, 10 deg tilt, aperture +-10 deg: every ray below the
  // horizon hits the seabed within range iff its depression exceeds asin(3 / 20).
  const long hits = r.castOnly(sonarPose(c));
  EXPECT_GT(hits, 0);
  EXPECT_LT(hits, c.raysPerFrame());
  const Isometry3 down = sonarPose(c) * Eigen::AngleAxisd(kPi / 2 - degToRad(10.0), Vector3::UnitY());
  EXPECT_EQ(r.castOnly(down), c.raysPerFrame());  // looking straight down: everything hits
}

// Rays per beam that do not fill whole 16-ray packets (20 = 16 + 4, 30 = 16 + 14 with sub-beam
// rays, and 8, less than one packet): the last packet's idle lanes must not count as rays.
// Against the hits worked out from the ray geometry (a flat seabed 10 m down, the tilted sonar
// 3 m above it).
TEST(Renderer, PartialPacketsCastExactlyTheirRays) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  for (const auto& [elevation, subbeam] : {std::pair{20, 1}, std::pair{10, 3}, std::pair{8, 1}}) {
    SonarConfig c;
    c.elevation_rays = elevation;
    c.subbeam_rays = subbeam;
    const SonarRenderer r(rays, c, scene.description.water, kDepth);
    const Isometry3 X = sonarPose(c);
    const std::vector<double> bearings = c.bearings();
    long expected = 0, borderline = 0;
    for (size_t b = 0; b < bearings.size(); ++b) {
      // The beam's azimuth extent, which its sub-beam rays tile (spacing to the neighbours).
      const size_t lo = b == 0 ? 0 : b - 1, hi = std::min(b + 1, bearings.size() - 1);
      const double width = (bearings[hi] - bearings[lo]) / double(hi - lo);
      for (int s = 0; s < subbeam; ++s)
        for (int k = 0; k < elevation; ++k) {
          const double theta = bearings[b] + ((s + 0.5) / subbeam - 0.5) * width;
          const double phi = -c.vertical_aperture_rad / 2 + (k + 0.5) * c.vertical_aperture_rad / elevation;
          const Vector3 d =
              X.linear() * Vector3(std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta), std::sin(phi));
          if (d.z() >= 0.0) continue;
          const double t = (X.translation().z() + kDepth) / -d.z();
          if (std::abs(t - c.max_range_m) < 0.05)
            ++borderline;
          else if (t < c.max_range_m)
            ++expected;
        }
    }
    const long hits = r.castOnly(X);
    const Isometry3 down = X * Eigen::AngleAxisd(kPi / 2 - degToRad(10.0), Vector3::UnitY());
    EXPECT_EQ(r.castOnly(down), c.raysPerFrame()) << elevation << " x " << subbeam;  // every ray, once
    EXPECT_GE(hits, expected) << elevation << " x " << subbeam;
    EXPECT_LE(hits, expected + borderline) << elevation << " x " << subbeam;
    EXPECT_LT(borderline, expected / 50) << elevation << " x " << subbeam;
    // And the frame formed from them is the same for any thread count and shows the seabed.
    SonarFrame one, two;
    {
      tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
      r.render(X, 1, 0, one);
    }
    r.render(X, 1, 0, two);
    EXPECT_EQ(one.polar_u8, two.polar_u8);
    EXPECT_GT(std::count(one.polar_instance.begin(), one.polar_instance.end(), kSeabedInstance), 0);
  }
}

// The hit table filled on vectors (AVX-512: lanes compressed, the rays' table fields loaded by
// packet, sub-beam tangents gathered) equals the hit-by-hit definition, bit for bit in every
// output, with the footprint's azimuth term on (a rolled sonar, so the rays' azimuth tangents
// are not level on the seabed) and packets that span sub-beams (20 = 16 + 4; 10 x 3 and 24 x 2
// rays, whose packets start mid sub-beam).
TEST(Renderer, VectorHitTableEqualsItsScalarDefinition) {
  const Scene scene = testScene(true, 8.0, 1.0);
  const RayScene rays(scene);
  for (const auto& [elevation, subbeam] : {std::pair{64, 1}, std::pair{20, 1}, std::pair{10, 3}, std::pair{24, 2}}) {
    SonarConfig c;
    c.elevation_rays = elevation;
    c.subbeam_rays = subbeam;
    c.mount_roll_rad = degToRad(12.0);
    ASSERT_TRUE(c.imaging.footprint_spreading);
    const SonarRenderer r(rays, c, scene.description.water, kDepth);
    SonarFrame vector, scalar;
    r.render(sonarPose(c), 3, 1, vector);
    SonarRenderer::setScalarHitTableForTesting(true);
    r.render(sonarPose(c), 3, 1, scalar);
    SonarRenderer::setScalarHitTableForTesting(false);
    EXPECT_TRUE(sameFrame(vector, scalar)) << elevation << " x " << subbeam;
    EXPECT_GT(std::count(vector.polar_instance.begin(), vector.polar_instance.end(), assetInstance(0)), 0);
  }
}

}  // namespace
}  // namespace flsim

namespace flsim {
namespace {

// Speckle multipliers of a frame: speckled / speckle-free intensity per polar cell (0 where dark).
std::vector<double> speckleRatio(const RayScene& rays, const Scene& scene, const Isometry3& X_MS) {
  SonarConfig c;
  c.imaging.noise = false;
  c.imaging.azimuth_leakage = false;
  SonarFrame with, without;
  SonarRenderer(rays, c, scene.description.water, kDepth).render(X_MS, 3, 0, with);
  c.imaging.speckle = SpeckleModel::kOff;
  SonarRenderer(rays, c, scene.description.water, kDepth).render(X_MS, 3, 0, without);
  std::vector<double> r(with.polar.size(), 0.0);
  for (size_t i = 0; i < r.size(); ++i)
    if (without.polar[i] > 0.0f) r[i] = with.polar[i] / without.polar[i];
  return r;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  long n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] <= 0.0 || b[i] <= 0.0) continue;
    sa += a[i], sb += b[i], saa += a[i] * a[i], sbb += b[i] * b[i], sab += a[i] * b[i], ++n;
  }
  const double ma = sa / n, mb = sb / n;
  return (sab / n - ma * mb) / std::sqrt((saa / n - ma * ma) * (sbb / n - mb * mb));
}

TEST(Renderer, SpeckleDecorrelatesAsTheSonarMoves) {
  const Scene scene = testScene(false);
  const RayScene rays(scene);
  const SonarConfig c;
  const auto still = speckleRatio(rays, scene, sonarPose(c));
  const auto nudged = speckleRatio(rays, scene, sonarPose(c, 0.002, 0.0));  // 2 mm: same scatterers
  const auto moved = speckleRatio(rays, scene, sonarPose(c, 0.5, 0.3));     // half a metre: new ones
  EXPECT_GT(correlation(still, nudged), 0.8);
  EXPECT_LT(std::abs(correlation(still, moved)), 0.1);
}

bool line(const void* p) {
  return reinterpret_cast<uintptr_t>(p) % 64 == 0;
}

TEST(SonarFrame, EveryArrayStartsOnACacheLine) {
  SonarFrame f;
  f.resize(37, 101, 63, 29);                   // sizes that are no multiple of a line
  f.polar_range.assign(f.polar.size(), 0.0f);  // (as a render with_ranges sizes them)
  f.fan_range.assign(f.fan.size(), 0.0f);
  const SonarFrame copy = f;
  for (const SonarFrame* g : {static_cast<const SonarFrame*>(&f), &copy}) {
    EXPECT_TRUE(line(g->polar.data()));
    EXPECT_TRUE(line(g->polar_u8.data()));
    EXPECT_TRUE(line(g->polar_instance.data()));
    EXPECT_TRUE(line(g->polar_range.data()));
    EXPECT_TRUE(line(g->echo.data()));
    EXPECT_TRUE(line(g->fan.data()));
    EXPECT_TRUE(line(g->fan_instance.data()));
    EXPECT_TRUE(line(g->fan_range.data()));
  }
}

}  // namespace
}  // namespace flsim
