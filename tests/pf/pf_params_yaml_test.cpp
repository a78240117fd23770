// Reading PfParams from YAML: keys, degrees at the boundary, strictness.
#include "flsim/pf/pf_params_yaml.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "flsim/util/error.h"

namespace flsim {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parsePfParams(YAML::Load(yaml), "run.yaml: pf");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PfParamsYaml, ReadsEverySection) {
  bool centre = true;
  const PfParams p = parsePfParams(YAML::Load(R"(
motion: {alpha1: 0.01, alpha3: 0.04, min_translation_std_m: 0.05, min_rotation_std_deg: 1}
sad: {eta: 0.01}
prec: {alpha: 3}
resample: {ess_threshold: 0.8}
recovery: {enabled: true, alpha_slow: 0.002, alpha_fast: 0.2, radius_m: 50}
kld: {enabled: true, bin_yaw_deg: 5, min_particles: 200, max_particles: 4000}
estimate: {cell_xy_m: 2, cell_yaw_deg: 45, max_modes: 4}
)"),
                                   "run.yaml: pf", &centre);
  EXPECT_DOUBLE_EQ(p.motion.alpha1, 0.01);
  EXPECT_DOUBLE_EQ(p.motion.alpha3, 0.04);
  EXPECT_DOUBLE_EQ(p.motion.alpha2, MotionNoise{}.alpha2);  // untouched keys keep defaults
  EXPECT_NEAR(p.motion.min_rotation_std_rad, degToRad(1.0), 1e-15);
  EXPECT_DOUBLE_EQ(p.sad.eta, 0.01);
  EXPECT_DOUBLE_EQ(p.prec.alpha, 3.0);
  EXPECT_DOUBLE_EQ(p.resample.ess_threshold, 0.8);
  EXPECT_TRUE(p.recovery.enabled);
  EXPECT_FALSE(centre);
  EXPECT_DOUBLE_EQ(p.recovery.radius_m, 50.0);
  EXPECT_TRUE(p.kld.enabled);
  EXPECT_NEAR(p.kld.bin_yaw_rad, degToRad(5.0), 1e-15);
  EXPECT_EQ(p.kld.max_particles, 4000);
  EXPECT_EQ(p.estimate.max_modes, 4);
  parsePfParams(YAML::Load("recovery: {centre_m: [10, -5]}"), "x", &centre);
  EXPECT_TRUE(centre);
}

TEST(PfParamsYaml, ErrorsNameTheKey) {
  EXPECT_NE(errorOf("prec: {alpha: 0.9}").find("run.yaml: pf.prec.alpha"), std::string::npos)
      << errorOf("prec: {alpha: 0.9}");
  EXPECT_NE(errorOf("sad: {eta: -1}").find("sad.eta"), std::string::npos);
  EXPECT_NE(errorOf("sad: {etta: 1}").find("etta"), std::string::npos);
  EXPECT_NE(errorOf("motion: {alpha1: .nan}").find("alpha1"), std::string::npos);
  EXPECT_NE(errorOf("kld: {min_particles: 10, max_particles: 5}").find("max_particles"), std::string::npos);
  EXPECT_NE(errorOf("recovery: {alpha_slow: 0.5, alpha_fast: 0.1}").find("alpha_fast"), std::string::npos);
  EXPECT_NE(errorOf("resample: 3").find("resample"), std::string::npos);
  EXPECT_NE(errorOf("filter: {}").find("filter"), std::string::npos);
  EXPECT_NE(errorOf("sad: {outlier_distance: -3}").find("sad.outlier_distance"), std::string::npos);
  EXPECT_NE(errorOf("sensor_reset: {likelihood_threshold: 1.5}").find("sensor_reset.likelihood_threshold"),
            std::string::npos);
  EXPECT_NE(errorOf("sensor_reset: {smoothing: 0}").find("sensor_reset.smoothing"), std::string::npos);
  EXPECT_NE(errorOf("sensor_reset: {max_fraction: .nan}").find("sensor_reset.max_fraction"), std::string::npos);
  EXPECT_NE(errorOf("sensor_reset: {center_std_px: -1}").find("sensor_reset.center_std_px"), std::string::npos);
  EXPECT_NE(errorOf("sensor_reset: {enabled: maybe}").find("enabled"), std::string::npos);
  EXPECT_NE(errorOf("sensor_reset: {fraction: 0.2}").find("fraction"), std::string::npos);
  // Bounded (far above, the particles' poses overflowed to NaN), and named and given in the
  // file's units (degrees, not the radians kept).
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"motion: {alpha1: 1e300}", "run.yaml: pf.motion.alpha1: must be in [0, 100], got 1e+300"},
      {"motion: {min_translation_std_m: 1e300}", "pf.motion.min_translation_std_m: must be in [0, 1000]"},
      {"motion: {min_rotation_std_deg: -1}", "pf.motion.min_rotation_std_deg: must be in [0, 180], got -1"},
      {"recovery: {enabled: true, radius_m: 1e300}", "pf.recovery.radius_m: must be in [0, 100000]"},
      {"estimate: {cell_yaw_deg: 0}", "pf.estimate.cell_yaw_deg: must be in (0, 180], got 0"},
      {"resample: {roughen_yaw_deg: 200}", "pf.resample.roughen_yaw_deg: must be in [0, 180], got 200"},
  };
  for (const auto& [text, message] : cases) EXPECT_NE(errorOf(text).find(message), std::string::npos) << errorOf(text);
}

TEST(PfParamsYaml, ReadsSensorResetAndTheOutlierCap) {
  const PfParams p = parsePfParams(YAML::Load(R"(
sad: {outlier_distance: 4}
sensor_reset: {enabled: true, likelihood_threshold: 0.6, smoothing: 0.2, max_fraction: 0.5,
               center_std_px: 3, angle_std_deg: 2}
)"),
                                   "run.yaml: pf");
  EXPECT_DOUBLE_EQ(p.sad.outlier_distance, 4.0);
  EXPECT_DOUBLE_EQ(p.sad.cap(), 4.0);
  EXPECT_TRUE(p.sensor_reset.enabled);
  EXPECT_DOUBLE_EQ(p.sensor_reset.likelihood_threshold, 0.6);
  EXPECT_DOUBLE_EQ(p.sensor_reset.smoothing, 0.2);
  EXPECT_DOUBLE_EQ(p.sensor_reset.max_fraction, 0.5);
  EXPECT_DOUBLE_EQ(p.sensor_reset.center_std_px, 3.0);
  EXPECT_NEAR(p.sensor_reset.angle_std_rad, degToRad(2.0), 1e-15);
  // Off by default: the paper's filter.
  const PfParams d = parsePfParams(YAML::Load("{}"), "x");
  EXPECT_FALSE(d.sensor_reset.enabled);
  EXPECT_EQ(d.sad.outlier_distance, 0.0);
}

}  // namespace
}  // namespace flsim
