// The closed loop: tracking converges on mission 1, runs are deterministic for any thread
// count, skipping frames in which no asset can appear changes nothing, the callback sees every
// frame.
#include "flsim/mission/mission_run.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>

#include "flsim/labels/place_region.h"
#include "flsim/util/error.h"
#include "mission_test_util.h"

namespace flsim {
namespace {

void expectSameRecords(const MissionResult& a, const MissionResult& b) {
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    const StepRecord &s = a.steps[i], &t = b.steps[i];
    ASSERT_EQ(s.estimate.x, t.estimate.x) << "frame " << i;
    ASSERT_EQ(s.estimate.y, t.estimate.y) << "frame " << i;
    ASSERT_EQ(s.estimate.yaw, t.estimate.yaw) << "frame " << i;
    ASSERT_EQ(s.ess, t.ess) << "frame " << i;
    ASSERT_EQ(s.detections, t.detections) << "frame " << i;
    ASSERT_EQ(s.region_class, t.region_class) << "frame " << i;
  }
}

TEST(MissionLoop, TrackingConvergesOnMission1WithSimulatedPerception) {
  const auto setup = testing::mission1();
  MissionOptions o;
  o.mode = RunMode::kTracking;
  o.observations = ObservationSet::kSadPrec;
  const MissionResult r = runMission(*setup, o);
  const MissionMetrics& m = r.metrics;
  EXPECT_EQ(r.particles, 1500u);  // the paper's tracking N
  EXPECT_EQ(m.frames, r.steps.size());
  EXPECT_NEAR(m.duration_s, setup->truth().duration(), 1e-9);
  EXPECT_GT(m.distance_m, 150.0);
  EXPECT_LT(m.final_position_error_m, 1.0);
  EXPECT_LT(std::abs(m.final_yaw_error_rad), degToRad(3.0));
  EXPECT_LT(m.mean_position_error_m, 0.5);
  EXPECT_LT(m.max_position_error_m, 2.0);
  // Perception did its job: most frames carried a true detection, and PRec mostly agreed.
  EXPECT_GT(double(m.true_detections) / double(m.frames), 0.5);
  EXPECT_GT(double(m.region_correct) / double(m.region_frames), 0.85);
  EXPECT_GT(m.mission_realtime_factor, 0.0);
  // Errors are consistent with the recorded poses.
  for (const StepRecord& s : r.steps)
    ASSERT_NEAR(s.position_error_m, std::hypot(s.estimate.x - s.truth.x, s.estimate.y - s.truth.y), 1e-12);
  EXPECT_EQ(r.estimate.size(), r.steps.size());
  EXPECT_EQ(r.truth.size(), setup->truth().samples.size());
  EXPECT_EQ(r.dead_reckoning.size(), r.truth.size());
}

TEST(MissionLoop, LocalizationFindsTheVehicleOnTheShortMission) {
  const auto setup = testing::shortMission();
  MissionOptions o;
  o.mode = RunMode::kLocalization;
  const MissionResult r = runMission(*setup, o);
  EXPECT_EQ(r.particles, 3000u);
  EXPECT_DOUBLE_EQ(r.init_radius_m, 100.0);
  EXPECT_GT(r.steps.front().position_error_m, 2.0);  // it starts lost...
  EXPECT_TRUE(r.metrics.converged);                  // ...and finds itself
  EXPECT_LT(r.metrics.convergence_distance_m, 40.0);
  EXPECT_LT(r.metrics.mean_position_error_after_convergence_m, 0.5);
  EXPECT_GE(r.metrics.convergence_distance_m, 0.0);
}

TEST(MissionLoop, SameSeedSameRecordsForAnyThreadCount) {
  const auto setup = testing::tinyMission();
  MissionOptions o;
  o.particles = 500;
  const MissionResult a = runMission(*setup, o);
  MissionResult b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    b = runMission(*setup, o);
  }
  expectSameRecords(a, b);
  o.seed = 2;
  const MissionResult c = runMission(*setup, o);
  int differ = 0;
  for (size_t i = 0; i < a.steps.size(); ++i) differ += a.steps[i].estimate.x != c.steps[i].estimate.x;
  EXPECT_GT(differ, int(a.steps.size()) / 2);
}

TEST(MissionLoop, SkippingFramesWithoutAssetsChangesNothing) {
  // Start 45 m from the nearest asset: the first frames cannot show any.
  const auto setup = testing::setupFromYaml(R"(
scene: plant.yaml
start: {x: 50, y: 30, yaw_deg: 200}
legs:
  - goto: {x: 25, y: 18}
  - inspect: {asset: wellhead, standoff_m: 7, laps: 1, direction: ccw}
)",
                                            "far");
  MissionOptions o;
  o.particles = 300;
  o.particle_snapshots = 0;
  const MissionResult skipped = runMission(*setup, o);
  o.render_all_frames = true;
  const MissionResult all = runMission(*setup, o);
  EXPECT_GT(skipped.metrics.frames - skipped.metrics.frames_rendered, 50u);
  EXPECT_EQ(all.metrics.frames_rendered, all.metrics.frames);
  expectSameRecords(skipped, all);
}

TEST(MissionLoop, CallbackSeesEveryFrame) {
  const auto setup = testing::tinyMission();
  MissionOptions o;
  o.particles = 200;
  size_t calls = 0, with_detections = 0;
  const MissionResult r = runMission(*setup, o, [&](const FrameView& v) {
    EXPECT_EQ(v.step.frame, calls);
    EXPECT_EQ(v.frame.width, setup->sonar().image_width_px);
    EXPECT_TRUE(v.step.rendered);
    EXPECT_EQ(int(v.detections.size()), v.step.detections);
    EXPECT_EQ(v.place.region_class, v.step.region_class);
    with_detections += !v.detections.empty();
    ++calls;
  });
  EXPECT_EQ(calls, r.steps.size());
  EXPECT_GT(with_detections, calls / 4);  // the wellhead is in view for part of the pass
}

TEST(MissionLoop, SadOnlyIgnoresPlaceRecognition) {
  const auto setup = testing::tinyMission();
  MissionOptions o;
  o.particles = 300;
  o.observations = ObservationSet::kSad;
  const MissionResult r = runMission(*setup, o);
  size_t recognised = 0;
  for (const StepRecord& s : r.steps) {
    ASSERT_FALSE(s.prec_applied);
    recognised += s.region_class != kNoneClass;  // still recorded, never used
  }
  EXPECT_GT(recognised, r.steps.size() / 4);
}

TEST(MissionLoop, InvalidOptionsAreRejected) {
  const auto setup = testing::tinyMission();
  MissionOptions o;
  o.converged_error_m = -1.0;
  EXPECT_THROW(runMission(*setup, o), Error);
  o = MissionOptions{};
  o.pf.prec.alpha = 1.0;
  EXPECT_THROW(runMission(*setup, o), Error);
  o = MissionOptions{};
  o.detector.miss_probability = 2.0;
  EXPECT_THROW(runMission(*setup, o), Error);
}

}  // namespace
}  // namespace flsim
