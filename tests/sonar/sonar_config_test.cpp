// SonarConfig: Gemini 720i defaults, validation naming the field, beam bearings, mount pose, and
// parsing from YAML.
#include "flsim/sonar/sonar_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "flsim/sonar/frame_io.h"
#include "flsim/sonar/sonar_config_yaml.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected flsim::Error";
  return "";
}

// The validate() message for the default config changed by `edit`.
std::string validateError(const std::function<void(SonarConfig&)>& edit) {
  SonarConfig c;
  edit(c);
  return errorOf([&] { c.validate("sonar"); });
}

TEST(SonarConfig, DefaultsAreGemini720i) {
  const SonarConfig c;
  EXPECT_DOUBLE_EQ(c.max_range_m, 20.0);
  EXPECT_NEAR(c.horizontal_fov_rad, 120.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(c.vertical_aperture_rad, 20.0 * kPi / 180.0, 1e-12);
  EXPECT_EQ(c.num_beams, 512);
  EXPECT_DOUBLE_EQ(c.frequency_hz, 720e3);
  EXPECT_EQ(c.image_width_px, 440);
  EXPECT_EQ(c.image_height_px, 512);
  EXPECT_NEAR(c.mount_tilt_rad, 10.0 * kPi / 180.0, 1e-12);
  EXPECT_LT(c.min_range_m, c.max_range_m);
  EXPECT_EQ(c.numRangeBins(), 512);
  EXPECT_EQ(c.raysPerFrame(), 512L * 64);
  EXPECT_NO_THROW(c.validate());
}

TEST(SonarConfig, ImpossibleValuesNameTheField) {
  struct Case {
    const char* what;
    std::function<void(SonarConfig&)> edit;
    std::vector<std::string> parts;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {"fov 180", [](SonarConfig& c) { c.horizontal_fov_rad = kPi; }, {"sonar.horizontal_fov_deg", "180"}},
      {"fov 0", [](SonarConfig& c) { c.horizontal_fov_rad = 0.0; }, {"sonar.horizontal_fov_deg"}},
      {"max <= min", [](SonarConfig& c) { c.max_range_m = 0.1; }, {"min_range_m", "max_range_m"}},
      {"max == min", [](SonarConfig& c) { c.max_range_m = c.min_range_m = 5.0; }, {"min_range_m", "max_range_m"}},
      {"num_beams 0", [](SonarConfig& c) { c.num_beams = 0; }, {"sonar.num_beams", "0"}},
      {"nan max range", [nan](SonarConfig& c) { c.max_range_m = nan; }, {"sonar.max_range_m", "nan"}},
      {"negative max range", [](SonarConfig& c) { c.max_range_m = -5.0; }, {"sonar.max_range_m", "-5"}},
      {"negative min range", [](SonarConfig& c) { c.min_range_m = -0.5; }, {"sonar.min_range_m", "-0.5", ">= 0"}},
      {"fov above 180",
       [](SonarConfig& c) { c.horizontal_fov_rad = degToRad(200.0); },
       {"sonar.horizontal_fov_deg", "200"}},
      {"negative range resolution",
       [](SonarConfig& c) { c.range_resolution_m = -0.01; },
       {"sonar.range_resolution_m", "-0.01"}},
      {"bearings not ascending",
       [](SonarConfig& c) {
         c.num_beams = 3;
         c.bearings_rad = {-0.1, 0.2, 0.1};
       },
       {"sonar.bearings_deg[2]", "ascending"}},
      {"bearings count mismatch",
       [](SonarConfig& c) {
         c.num_beams = 4;
         c.bearings_rad = {-0.1, 0.0, 0.1};
       },
       {"sonar.bearings_deg", "4", "3"}},
      {"bearing outside fov",
       [](SonarConfig& c) {
         c.num_beams = 2;
         c.bearings_rad = {-0.1, degToRad(70.0)};
       },
       {"sonar.bearings_deg[1]"}},
      {"image width 0", [](SonarConfig& c) { c.image_width_px = 0; }, {"sonar.image.width_px", "0"}},
      {"image height -1", [](SonarConfig& c) { c.image_height_px = -1; }, {"sonar.image.height_px"}},
      {"aperture 90", [](SonarConfig& c) { c.vertical_aperture_rad = kPi / 2; }, {"sonar.vertical_aperture_deg"}},
      {"elevation rays 0", [](SonarConfig& c) { c.elevation_rays = 0; }, {"sonar.elevation_rays"}},
      {"frequency nan", [nan](SonarConfig& c) { c.frequency_hz = nan; }, {"sonar.frequency_hz"}},
      {"tilt 90", [](SonarConfig& c) { c.mount_tilt_rad = kPi / 2; }, {"sonar.mount.tilt_deg"}},
      {"dynamic range 0", [](SonarConfig& c) { c.imaging.dynamic_range_db = 0.0; }, {"sonar.imaging.dynamic_range_db"}},
  };
  for (const Case& k : cases) {
    const std::string msg = validateError(k.edit);
    for (const std::string& part : k.parts) EXPECT_TRUE(contains(msg, part)) << k.what << ": " << msg;
  }
}

TEST(SonarConfig, WhereIsThePrefix) {
  SonarConfig c;
  c.num_beams = 0;
  const std::string msg = errorOf([&] { c.validate("rig.yaml: sonar"); });
  EXPECT_EQ(msg.rfind("rig.yaml: sonar.num_beams", 0), 0u) << msg;
}

TEST(SonarConfig, UniformBearings) {
  const SonarConfig c;
  const std::vector<double> b = c.bearings();
  const size_t n = b.size();
  ASSERT_EQ(n, 512u);
  const double fov = c.horizontal_fov_rad;
  EXPECT_NEAR(b.front(), -fov / 2 + fov / (2.0 * n), 1e-12);
  EXPECT_NEAR(b.back(), fov / 2 - fov / (2.0 * n), 1e-12);
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) {
      EXPECT_GT(b[i], b[i - 1]);
      EXPECT_NEAR(b[i] - b[i - 1], fov / n, 1e-12);
    }
    EXPECT_NEAR(b[i], -b[n - 1 - i], 1e-12);
  }
}

TEST(SonarConfig, SineBearingsHaveEqualSineSteps) {
  SonarConfig c;
  c.bearing_spacing = BearingSpacing::kSine;
  c.num_beams = 256;
  const std::vector<double> b = c.bearings();
  ASSERT_EQ(b.size(), 256u);
  const double s = std::sin(c.horizontal_fov_rad / 2);
  const double step = 2.0 * s / 256;
  EXPECT_NEAR(std::sin(b.front()), -s + step / 2, 1e-12);
  for (size_t i = 1; i < b.size(); ++i) {
    EXPECT_GT(b[i], b[i - 1]);
    EXPECT_NEAR(std::sin(b[i]) - std::sin(b[i - 1]), step, 1e-12);
    EXPECT_NEAR(b[i], -b[b.size() - 1 - i], 1e-12);
  }
  // Denser towards the edges than in the middle (in angle).
  EXPECT_LT(b[128] - b[127], b[1] - b[0]);
}

TEST(SonarConfig, ExplicitBearingsAreReturned) {
  SonarConfig c;
  c.num_beams = 3;
  c.horizontal_fov_rad = 1.0;  // the beams span +-0.5 rad (the last within a spacing of the edge)
  c.bearings_rad = {-0.5, 0.0, 0.25};
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.bearings(), (std::vector<double>{-0.5, 0.0, 0.25}));
}

// A table must fill the fan (else the remap stretches its edge beams across the rest): each edge
// beam within one spacing of its side of the FoV. The generated tables are half a spacing in.
TEST(SonarConfig, BearingTableMustSpanTheFov) {
  for (const BearingSpacing spacing : {BearingSpacing::kUniform, BearingSpacing::kSine}) {
    SonarConfig c;
    c.bearing_spacing = spacing;
    c.bearings_rad = c.bearings();
    EXPECT_NO_THROW(c.validate());
  }
  SonarConfig c;
  c.num_beams = 3;
  c.bearings_rad = {degToRad(-10.0), 0.0, degToRad(10.0)};  // in a 120 deg fan
  const std::string msg = errorOf([&] { c.validate(); });
  EXPECT_TRUE(contains(msg, "sonar.bearings_deg")) << msg;
  EXPECT_TRUE(contains(msg, "span horizontal_fov_deg (120)")) << msg;
  c.horizontal_fov_rad = degToRad(40.0);  // edges 20 deg out: 10 deg past each edge beam, one spacing
  EXPECT_NO_THROW(c.validate());
  c.horizontal_fov_rad = degToRad(40.1);
  EXPECT_THROW(c.validate(), Error);
  c.horizontal_fov_rad = degToRad(40.0);
  c.bearings_rad = {degToRad(-10.0), 0.0, degToRad(5.0)};  // the starboard side is fine, port is not
  EXPECT_THROW(c.validate(), Error);
  c.num_beams = 1;  // one beam covers the whole fan
  c.bearings_rad = {0.0};
  EXPECT_NO_THROW(c.validate());
}

TEST(SonarConfig, MountPosePointsBoresightDown) {
  const SonarConfig c;
  const Isometry3 X_BS = c.mountPose();
  const Vector3 boresight = X_BS.linear().col(0);
  EXPECT_NEAR(boresight.z(), -std::sin(degToRad(10.0)), 1e-12);
  EXPECT_NEAR(boresight.x(), std::cos(degToRad(10.0)), 1e-12);
  EXPECT_NEAR(boresight.y(), 0.0, 1e-12);
  EXPECT_NEAR((X_BS.linear().col(1) - Vector3::UnitY()).norm(), 0.0, 1e-12);  // y stays to port
  EXPECT_NEAR((X_BS.translation() - Vector3(0.5, 0.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(ParseSonarConfig, ReadsKeysOverDefaults) {
  const YAML::Node n = YAML::Load(
      "horizontal_fov_deg: 90\n"
      "max_range_m: 30\n"
      "num_beams: 256\n"
      "bearing_spacing: sine\n"
      "frequency_hz: 1.2e6\n"
      "mount: {x_m: 1.0, z_m: -0.2, tilt_deg: 15}\n"
      "image: {width_px: 300, height_px: 400}\n"
      "imaging: {speckle: rayleigh, speckle_mode: frame, tvg: false, gamma: 0.5}\n");
  const SonarConfig c = parseSonarConfig(n, "test.yaml: sonar");
  EXPECT_NEAR(c.horizontal_fov_rad, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(c.max_range_m, 30.0);
  EXPECT_EQ(c.num_beams, 256);
  EXPECT_EQ(c.bearing_spacing, BearingSpacing::kSine);
  EXPECT_DOUBLE_EQ(c.frequency_hz, 1.2e6);
  EXPECT_NEAR(c.range_resolution_m, 30.0 / 512.0, 1e-12);  // follows max_range_m
  EXPECT_DOUBLE_EQ(c.mount_offset_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(c.mount_offset_m.y(), 0.0);  // default kept
  EXPECT_DOUBLE_EQ(c.mount_offset_m.z(), -0.2);
  EXPECT_NEAR(c.mount_tilt_rad, degToRad(15.0), 1e-12);
  EXPECT_EQ(c.image_width_px, 300);
  EXPECT_EQ(c.image_height_px, 400);
  EXPECT_EQ(c.imaging.speckle, SpeckleModel::kRayleigh);
  EXPECT_EQ(c.imaging.speckle_mode, SpeckleMode::kFrame);
  EXPECT_FALSE(c.imaging.tvg);
  EXPECT_TRUE(c.imaging.noise);  // default kept
  EXPECT_DOUBLE_EQ(c.imaging.gamma, 0.5);
  // Untouched keys keep the Gemini defaults.
  EXPECT_NEAR(c.vertical_aperture_rad, degToRad(20.0), 1e-12);
  EXPECT_EQ(c.elevation_rays, 64);
}

TEST(ParseSonarConfig, GeminiFileEqualsDefaults) {
  const SonarConfig c = loadSonarConfig(std::string(FLSIM_SOURCE_DIR) + "/scenes/gemini720i.yaml");
  const SonarConfig d;
  // Every field, the imaging block's too, as frame files record them.
  EXPECT_EQ(sonarConfigJson(c).dump(2), sonarConfigJson(d).dump(2));
  EXPECT_DOUBLE_EQ(c.max_range_m, d.max_range_m);
  EXPECT_DOUBLE_EQ(c.min_range_m, d.min_range_m);
  EXPECT_NEAR(c.horizontal_fov_rad, d.horizontal_fov_rad, 1e-12);
  EXPECT_NEAR(c.vertical_aperture_rad, d.vertical_aperture_rad, 1e-12);
  EXPECT_EQ(c.num_beams, d.num_beams);
  EXPECT_DOUBLE_EQ(c.range_resolution_m, d.range_resolution_m);
  EXPECT_NEAR(c.mount_tilt_rad, d.mount_tilt_rad, 1e-12);
  EXPECT_EQ(c.image_width_px, d.image_width_px);
  EXPECT_EQ(c.image_height_px, d.image_height_px);
}

TEST(ParseSonarConfig, ExplicitBearingsInDegrees) {
  const SonarConfig c = parseSonarConfig(
      YAML::Load("num_beams: 3\nhorizontal_fov_deg: 30\nbearings_deg: [-10, 0, 10]\n"), "s.yaml: sonar");
  ASSERT_EQ(c.bearings().size(), 3u);
  EXPECT_NEAR(c.bearings()[0], degToRad(-10.0), 1e-12);
  EXPECT_NEAR(c.bearings()[2], degToRad(10.0), 1e-12);
}

TEST(ParseSonarConfig, RejectsWithKeyNamed) {
  struct Case {
    const char* yaml;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {"max_rnage_m: 30\n", {"s.yaml: sonar.max_rnage_m", "unknown"}},
      {"mount: {tilt: 5}\n", {"sonar.mount.tilt"}},
      {"image: {width: 300}\n", {"sonar.image.width"}},
      {"imaging: {speckel: off}\n", {"sonar.imaging.speckel"}},
      {"bearing_spacing: cosine\n", {"sonar.bearing_spacing", "cosine"}},
      {"imaging: {speckle: gaussian}\n", {"sonar.imaging.speckle", "gaussian"}},
      {"imaging: {speckle_mode: sometimes}\n", {"sonar.imaging.speckle_mode", "sometimes"}},
      {"imaging: {tvg: perhaps}\n", {"sonar.imaging.tvg", "perhaps"}},
      {"horizontal_fov_deg: 180\n", {"sonar.horizontal_fov_deg", "180"}},
      {"max_range_m: -5\n", {"sonar.max_range_m", "-5"}},
      {"max_range_m: .nan\n", {"sonar.max_range_m"}},
      {"num_beams: 1.5\n", {"sonar.num_beams", "1.5"}},
      {"num_beams: -2\n", {"sonar.num_beams"}},
      {"num_beams: many\n", {"sonar.num_beams", "many"}},
      {"num_beams: 3\nbearings_deg: [0, -10, 10]\n", {"sonar.bearings_deg[1]"}},
      {"bearings_deg: [0, 1]\n", {"sonar.bearings_deg"}},
      {"[1, 2, 3]\n", {"s.yaml: sonar"}},
  };
  for (const Case& k : cases) {
    const std::string msg = errorOf([&] { parseSonarConfig(YAML::Load(k.yaml), "s.yaml: sonar"); });
    for (const std::string& part : k.parts) EXPECT_TRUE(contains(msg, part)) << k.yaml << " -> " << msg;
  }
}

}  // namespace
}  // namespace flsim
