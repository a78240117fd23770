// Run configuration: the paper's defaults, the YAML config, and its errors.
#include "flsim/mission/mission_options.h"

#include <gtest/gtest.h>

#include "flsim/util/error.h"

namespace flsim {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parseRunConfig(YAML::Load(yaml), "run.yaml:");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MissionOptions, PaperDefaults) {
  MissionOptions o;
  o.mode = RunMode::kLocalization;
  EXPECT_EQ(o.effectiveParticles(), 3000u);
  EXPECT_DOUBLE_EQ(o.effectiveInitRadius(), 100.0);
  o.mode = RunMode::kTracking;
  EXPECT_EQ(o.effectiveParticles(), 1500u);
  EXPECT_DOUBLE_EQ(o.effectiveInitRadius(), 1.0);
  EXPECT_NEAR(o.tracking_yaw_half_width_rad, kPi / 20, 1e-15);
  o.particles = 42;
  o.init_radius_m = 3.0;
  EXPECT_EQ(o.effectiveParticles(), 42u);
  EXPECT_DOUBLE_EQ(o.effectiveInitRadius(), 3.0);
}

TEST(MissionOptions, ConfigFileSetsEverySection) {
  const MissionOptions o = parseRunConfig(YAML::Load(R"(
mode: localization
observations: sad
particles: 2000
seed: 7
init: {radius_m: 50, yaw_half_width_deg: 5}
convergence: {error_m: 0.5, yaw_deg: 5}
snapshots: {count: 3, max_particles: 100}
render_all_frames: true
pf: {sad: {eta: 0.002}, prec: {alpha: 3}, recovery: {enabled: true, centre_m: [1, 2]}}
detector: {center_noise_px: 2, angle_noise_deg: 3}
place_recognizer: {wrong_region_probability: 0.1}
)"),
                                          "run.yaml:");
  EXPECT_EQ(o.mode, RunMode::kLocalization);
  EXPECT_EQ(o.observations, ObservationSet::kSad);
  EXPECT_EQ(o.particles, 2000u);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_DOUBLE_EQ(o.init_radius_m, 50.0);
  EXPECT_NEAR(o.tracking_yaw_half_width_rad, degToRad(5.0), 1e-15);
  EXPECT_DOUBLE_EQ(o.converged_error_m, 0.5);
  EXPECT_EQ(o.particle_snapshots, 3);
  EXPECT_EQ(o.snapshot_max_particles, 100u);
  EXPECT_TRUE(o.render_all_frames);
  EXPECT_DOUBLE_EQ(o.pf.sad.eta, 0.002);
  EXPECT_DOUBLE_EQ(o.pf.prec.alpha, 3.0);
  EXPECT_TRUE(o.pf.recovery.enabled);
  EXPECT_FALSE(o.recovery_around_start);  // the file placed the recovery disc itself
  EXPECT_DOUBLE_EQ(o.detector.center_noise_px, 2.0);
  EXPECT_DOUBLE_EQ(o.place.wrong_region_probability, 0.1);
}

TEST(MissionOptions, ErrorsNameFileAndKey) {
  EXPECT_NE(errorOf("mode: lost").find("run.yaml: mode: must be localization or tracking"), std::string::npos)
      << errorOf("mode: lost");
  EXPECT_NE(errorOf("observations: prec").find("observations"), std::string::npos);
  EXPECT_NE(errorOf("particle: 10").find("particle"), std::string::npos);
  EXPECT_NE(errorOf("init: {radius_m: -1}").find("init.radius_m"), std::string::npos);
  EXPECT_NE(errorOf("convergence: {error_m: 0}").find("convergence.error_m"), std::string::npos);
  EXPECT_NE(errorOf("pf: {prec: {alpha: 1}}").find("pf.prec.alpha"), std::string::npos);
  EXPECT_NE(errorOf("detector: {miss_probability: -0.1}").find("detector.miss_probability"), std::string::npos);
  EXPECT_NE(errorOf("particles: -3").find("particles"), std::string::npos);
  // 0 is no particle count (it ran with the mode's default), nor a cloud of 0 (it was made 1).
  EXPECT_NE(errorOf("particles: 0").find("run.yaml: particles: must be in [1, 10000000], got 0"), std::string::npos)
      << errorOf("particles: 0");
  EXPECT_NE(errorOf("snapshots: {max_particles: 0}").find("snapshots.max_particles: must be >= 1, got 0"),
            std::string::npos)
      << errorOf("snapshots: {max_particles: 0}");
  EXPECT_NE(errorOf("init: {radius_m: 1e300}").find("init.radius_m: must be in [0, 100000]"), std::string::npos)
      << errorOf("init: {radius_m: 1e300}");
  EXPECT_THROW(parseRunMode("Tracking", "--mode"), Error);
  EXPECT_EQ(parseObservationSet("sad+prec", "--obs"), ObservationSet::kSadPrec);
  EXPECT_THROW(loadRunConfig("/nonexistent/run.yaml"), Error);
}

}  // namespace
}  // namespace flsim
