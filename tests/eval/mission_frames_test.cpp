// The render cache: a run from renderMissionFrames' pixel counts gives the same records, bit for
// bit, as a run that renders every frame itself, for any seed, mode and observation set.
#include "flsim/mission/mission_frames.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "../mission/mission_test_util.h"
#include "flsim/labels/obb_from_pixels.h"
#include "flsim/mission/mission_run.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

void expectIdentical(const MissionResult& a, const MissionResult& b) {
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    const StepRecord &s = a.steps[i], &t = b.steps[i];
    ASSERT_EQ(s.t_s, t.t_s) << i;
    ASSERT_EQ(s.distance_m, t.distance_m) << i;
    ASSERT_EQ(s.estimate.x, t.estimate.x) << i;
    ASSERT_EQ(s.estimate.y, t.estimate.y) << i;
    ASSERT_EQ(s.estimate.yaw, t.estimate.yaw) << i;
    ASSERT_EQ(s.position_error_m, t.position_error_m) << i;
    ASSERT_EQ(s.yaw_error_rad, t.yaw_error_rad) << i;
    ASSERT_EQ(s.position_std_m, t.position_std_m) << i;
    ASSERT_EQ(s.ess, t.ess) << i;
    ASSERT_EQ(s.resampled, t.resampled) << i;
    ASSERT_EQ(s.clusters, t.clusters) << i;
    ASSERT_EQ(s.detections, t.detections) << i;
    ASSERT_EQ(s.true_detections, t.true_detections) << i;
    ASSERT_EQ(s.detections_used, t.detections_used) << i;
    ASSERT_EQ(s.region_class, t.region_class) << i;
    ASSERT_EQ(s.true_region_class, t.true_region_class) << i;
    ASSERT_EQ(s.prec_applied, t.prec_applied) << i;
    ASSERT_EQ(s.rendered, t.rendered) << i;
  }
}

// The render rule may only skip frames without asset pixels: from sonar poses all round the
// wellhead (inside, outside and at the edges of the fan, above and level), every frame the rule
// skips renders no asset pixel, and the rule does skip the ones facing away.
TEST(MissionFrames, RenderRuleNeverSkipsAFrameShowingAnAsset) {
  const auto setup = testing::tinyMission();
  const Scene& scene = setup->scene();
  const Vector3 c = scene.assets[1].pose().translation();  // the wellhead
  const Isometry3 X_BS = setup->sonar().mountPose();
  SonarFrame frame;
  int skipped = 0, shown = 0;
  for (int i = 0; i < 240; ++i) {
    const double bearing = 2.0 * kPi * i / 240.0;              // of the sonar from the asset
    const double dist = 2.0 + 20.0 * ((i * 7) % 24) / 23.0;    // 2 .. 22 m: across R_max = 20 m
    const double look = bearing + kPi + degToRad(5.0 * ((i * 5) % 37) - 90.0);  // +-90 deg off the asset
    Pose3 p;
    p.x = c.x() + dist * std::cos(bearing);
    p.y = c.y() + dist * std::sin(bearing);
    p.z = scene.seabedZ() + (i % 2 ? 3.0 : 8.0);
    p.yaw = look;
    const Isometry3 X_MS = p.toIsometry() * X_BS;
    setup->renderer().render(X_MS, 1, uint64_t(i), frame);
    const long pixels = assetPixelCounts(frame, scene.assets.size())[1];
    if (!assetsCanAppear(*setup, X_MS)) {
      ++skipped;
      EXPECT_EQ(pixels, 0) << "pose " << i;
    }
    shown += pixels > 0;
  }
  EXPECT_GT(skipped, 60);  // facing away or too far
  EXPECT_GT(shown, 40);
}

TEST(MissionFrames, CachedRunEqualsRenderedRunBitForBit) {
  // Starts 45 m from the nearest asset (skipped frames), then passes the wellhead.
  const auto setup = testing::setupFromYaml(R"(
scene: plant.yaml
start: {x: 45, y: 0, yaw_deg: 180}
legs:
  - goto: {x: 10, y: 2}
  - goto: {x: 10, y: 16}
)",
                                            "cachetest");
  const MissionFrames frames = renderMissionFrames(*setup);
  EXPECT_EQ(frames.asset_pixels.size(), missionSonarPoses(*setup).size());
  EXPECT_GT(frames.frames_rendered, 20u);
  EXPECT_LT(frames.frames_rendered, frames.asset_pixels.size());  // some frames cannot show an asset
  long seen = 0;
  for (const auto& c : frames.asset_pixels)
    for (long n : c) seen += n;
  EXPECT_GT(seen, 1000);
  int cases = 0;
  for (uint64_t seed : {7u, 12345u}) {
    MissionOptions o;
    o.seed = seed;
    o.mode = seed == 7u ? RunMode::kTracking : RunMode::kLocalization;
    o.observations = seed == 7u ? ObservationSet::kSadPrec : ObservationSet::kSad;
    o.particles = 300;
    {
      const MissionResult rendered = runMission(*setup, o);
      const MissionResult cached = runMission(*setup, o, {}, &frames);
      expectIdentical(rendered, cached);
      EXPECT_EQ(rendered.metrics.true_detections, cached.metrics.true_detections);
      EXPECT_GT(cached.metrics.true_detections, 10u);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 2);
}

TEST(MissionFrames, CountsDoNotDependOnTheThreadCount) {
  const auto setup = testing::tinyMission();
  const MissionFrames a = renderMissionFrames(*setup);
  MissionFrames b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    b = renderMissionFrames(*setup);
  }
  EXPECT_EQ(a.asset_pixels, b.asset_pixels);
  EXPECT_EQ(a.frames_rendered, b.frames_rendered);
}

TEST(MissionFrames, CacheOfAnotherMissionIsRejected) {
  const auto tiny = testing::tinyMission();
  MissionFrames frames;
  frames.asset_pixels.assign(3, std::vector<long>(tiny->scene().assets.size(), 0));
  MissionOptions o;
  o.particles = 100;
  EXPECT_THROW(runMission(*tiny, o, {}, &frames), Error);
  frames.asset_pixels.assign(missionSonarPoses(*tiny).size(), std::vector<long>(1, 0));
  EXPECT_THROW(runMission(*tiny, o, {}, &frames), Error);
}

}  // namespace
}  // namespace flsim
