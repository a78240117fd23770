// Simulated perception: visibility from the instance map, the detector's error model, the place
// recogniser's confusions, determinism.
#include "flsim/perception/simulated_perception.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flsim/labels/place_region.h"
#include "flsim/perception/detector_classes.h"
#include "flsim/perception/perception_yaml.h"
#include "flsim/scene/ray_scene.h"
#include "flsim/sonar/renderer.h"
#include "flsim/util/error.h"

namespace flsim {
namespace {

// Three box assets on the seabed (z = -30): two share the class "manifold".
Scene testScene() {
  Scene s;
  auto add = [&](const char* name, const char* cls, double x, double y, double yaw_deg, double lx, double ly) {
    AssetSpec spec;
    spec.name = name;
    spec.class_name = cls;
    spec.pose.x = x, spec.pose.y = y, spec.pose.z = -30.0, spec.pose.yaw = degToRad(yaw_deg);
    addAsset(s, spec, makeBoxMesh(lx, ly, 2.0), Material{});
  };
  add("m0", "manifold", 0, 0, 20, 6, 4);
  add("w1", "wellhead", 30, 0, 0, 3, 3);
  add("m2", "manifold", -40, 10, 70, 6, 4);
  return s;
}

// A vehicle 10 m from asset 0, facing it, 3 m above the seabed.
Isometry3 sonarSeeingAsset0(const SonarConfig& sonar) {
  const Pose2 vehicle{-10.0 * std::cos(0.3), -10.0 * std::sin(0.3), 0.3};
  return vehicle.toIsometry(-27.0) * sonar.mountPose();
}

// A frame whose instance map shows `pixels` pixels of asset j (and nothing else). Simulated
// perception only counts instance pixels, so a small 100 x 100 map keeps 20,000-frame
// statistics fast.
SonarFrame frameShowing(size_t j, int pixels) {
  SonarFrame f;
  f.resize(8, 8, 100, 100);
  for (int k = 0; k < pixels; ++k) f.fan_instance[size_t(10 * 100 + 10 + (k / 40) * 100 + k % 40)] = assetInstance(j);
  return f;
}

PerceptionInput input(const SonarFrame& f, const Isometry3& X_MS, uint64_t frame_index) {
  PerceptionInput in;
  in.frame = &f;
  in.X_MS_true = X_MS;
  in.frame_index = frame_index;
  return in;
}

TEST(DetectorClasses, FirstAppearanceOrderSharedNames) {
  const Scene s = testScene();
  EXPECT_EQ(detectorClassNames(s), (std::vector<std::string>{"manifold", "wellhead"}));
  EXPECT_EQ(assetDetectorClasses(s), (std::vector<int>{0, 1, 0}));
}

TEST(SimulatedDetector, ErrorModelStatistics) {
  const Scene scene = testScene();
  const SonarConfig sonar;
  SimulatedDetectorParams p;  // defaults: 10 % misses, 3 px, 4 deg, 2 % confusion, 0.05 FP/frame
  const SimulatedDetector det(scene, sonar, p);
  const Isometry3 X_MS = sonarSeeingAsset0(sonar);
  const Obb label = projectObb(X_MS, scene.assets[0].pose(), scene.assets[0].footprint_m, ProjectionModel(sonar));
  ASSERT_TRUE(label.in_view);
  const SonarFrame f = frameShowing(0, 400);
  const int frames = 20000;
  int detected = 0, confused = 0, false_pos = 0;
  double su = 0, su2 = 0, sv2 = 0, sa2 = 0, ssize = 0;
  std::vector<Detection> out;
  for (int k = 0; k < frames; ++k) {
    det.detect(input(f, X_MS, uint64_t(k)), out);
    for (const Detection& d : out) {
      if (d.source_asset < 0) {
        ++false_pos;
        EXPECT_GE(d.score, 0.25);
        continue;
      }
      ASSERT_EQ(d.source_asset, 0);
      ++detected;
      confused += d.class_id != 0;
      const Vector2 e = d.center_px - label.center;
      su += e.x(), su2 += e.x() * e.x(), sv2 += e.y() * e.y();
      const double da = std::remainder(d.angle_rad - label.angle, kPi);
      sa2 += da * da;
      ssize += d.size_px.x() / label.size.x();
      EXPECT_GE(d.angle_rad, -kPi / 2);
      EXPECT_LT(d.angle_rad, kPi / 2);
    }
  }
  EXPECT_NEAR(double(detected) / frames, 0.90, 0.01);
  EXPECT_NEAR(double(confused) / detected, 0.02, 0.004);
  EXPECT_NEAR(double(false_pos) / frames, 0.05, 0.006);
  EXPECT_NEAR(su / detected, 0.0, 0.1);
  EXPECT_NEAR(std::sqrt(su2 / detected), 3.0, 0.1);
  EXPECT_NEAR(std::sqrt(sv2 / detected), 3.0, 0.1);
  EXPECT_NEAR(radToDeg(std::sqrt(sa2 / detected)), 4.0, 0.15);
  EXPECT_NEAR(ssize / detected, 1.0, 0.01);
}

TEST(SimulatedDetector, OnlyWhatTheInstanceMapShows) {
  const Scene scene = testScene();
  const SonarConfig sonar;
  SimulatedDetectorParams p;
  p.miss_probability = 0.0;
  p.false_positives_per_frame = 0.0;
  const SimulatedDetector det(scene, sonar, p);
  const Isometry3 X_MS = sonarSeeingAsset0(sonar);
  std::vector<Detection> out;
  // Below the pixel threshold: nothing, even though the pose would project the asset in view.
  det.detect(input(frameShowing(0, 29), X_MS, 0), out);
  EXPECT_TRUE(out.empty());
  det.detect(input(frameShowing(0, 30), X_MS, 0), out);
  EXPECT_EQ(out.size(), 1u);
  // Pixels of asset 1, which lies 40 m away (its origin is outside the fan): no detection.
  det.detect(input(frameShowing(1, 500), X_MS, 0), out);
  EXPECT_TRUE(out.empty());
  EXPECT_THROW(det.detect(PerceptionInput{}, out), Error);
}

TEST(SimulatedDetector, NoiseFreeDetectionIsTheLabel) {
  const Scene scene = testScene();
  const SonarConfig sonar;
  SimulatedDetectorParams p;
  p.miss_probability = p.center_noise_px = p.angle_noise_rad = p.size_noise = p.class_confusion = 0.0;
  p.false_positives_per_frame = 0.0;
  const SimulatedDetector det(scene, sonar, p);
  const Isometry3 X_MS = sonarSeeingAsset0(sonar);
  const Obb label = projectObb(X_MS, scene.assets[0].pose(), scene.assets[0].footprint_m, ProjectionModel(sonar));
  std::vector<Detection> out;
  det.detect(input(frameShowing(0, 400), X_MS, 7), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR((out[0].center_px - label.center).norm(), 0.0, 1e-12);
  EXPECT_NEAR(out[0].angle_rad, label.angle, 1e-12);
  EXPECT_NEAR((out[0].size_px - label.size).norm(), 0.0, 1e-12);
  EXPECT_EQ(out[0].class_id, 0);
  EXPECT_GT(out[0].score, 0.5);
  const Obb back = out[0].toObb();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR((back.corners[size_t(k)] - label.corners[size_t(k)]).norm(), 0.0, 1e-9);
}

TEST(SimulatedDetector, DeterministicPerFrameAndSeed) {
  const Scene scene = testScene();
  const SonarConfig sonar;
  SimulatedDetectorParams p;
  p.false_positives_per_frame = 0.5;
  const SimulatedDetector a(scene, sonar, p);
  p.seed = 99;
  const SimulatedDetector b(scene, sonar, p);
  const SonarFrame f = frameShowing(0, 400);
  const Isometry3 X_MS = sonarSeeingAsset0(sonar);
  std::vector<Detection> d1, d2, d3;
  int differ = 0;
  for (uint64_t k = 0; k < 50; ++k) {
    a.detect(input(f, X_MS, k), d1);
    a.detect(input(f, X_MS, k), d2);
    b.detect(input(f, X_MS, k), d3);
    ASSERT_EQ(d1.size(), d2.size());
    for (size_t i = 0; i < d1.size(); ++i) ASSERT_EQ(d1[i].center_px, d2[i].center_px);
    differ += d1.size() != d3.size() || (!d1.empty() && d1[0].center_px != d3[0].center_px);
  }
  EXPECT_GT(differ, 40);
}

TEST(SimulatedPlaceRecognizer, ConfusionRates) {
  const Scene scene = testScene();
  const SonarConfig sonar;
  const SimulatedPlaceRecognizer rec(scene, sonar, SimulatedPlaceParams{});
  const Isometry3 X_MS = sonarSeeingAsset0(sonar);
  const int truth = regionClassId(0, placeRegion(X_MS.translation(), scene.assets[0].pose()));
  const SonarFrame f = frameShowing(0, 400);
  const int frames = 20000;
  int correct = 0, none = 0, wrong_same_asset = 0;
  for (int k = 0; k < frames; ++k) {
    const PlaceRecognition r = rec.recognize(input(f, X_MS, uint64_t(k)));
    ASSERT_EQ(r.true_class, truth);
    if (r.region_class == truth)
      ++correct;
    else if (r.region_class == kNoneClass)
      ++none;
    else if (regionClassAsset(r.region_class) == 0)
      ++wrong_same_asset;
    else
      FAIL() << "a confusion named another asset: " << r.region_class;
  }
  EXPECT_NEAR(double(correct) / frames, 0.92, 0.006);
  EXPECT_NEAR(double(none) / frames, 0.03, 0.004);
  EXPECT_NEAR(double(wrong_same_asset) / frames, 0.05, 0.005);
  // Nothing in view: mostly none, 2 % spurious regions.
  int spurious = 0;
  const SonarFrame empty = frameShowing(0, 0);
  for (int k = 0; k < frames; ++k) {
    const PlaceRecognition r = rec.recognize(input(empty, X_MS, uint64_t(k)));
    ASSERT_EQ(r.true_class, kNoneClass);
    if (r.region_class != kNoneClass) {
      ++spurious;
      ASSERT_GE(r.region_class, 1);
      ASSERT_LT(r.region_class, numRegionClasses(3));
    }
  }
  EXPECT_NEAR(double(spurious) / frames, 0.02, 0.004);
}

TEST(SimulatedPerception, RenderedFrameEndToEnd) {
  // A real render: the box asset 10 m ahead is in the instance map and detected where its
  // label says.
  const Scene scene = testScene();
  SonarConfig sonar;
  sonar.num_beams = 128;
  sonar.elevation_rays = 16;
  const RayScene rays(scene);
  const SonarRenderer renderer(rays, sonar, scene.description.water, 27.0);
  const Isometry3 X_MS = sonarSeeingAsset0(sonar);
  SonarFrame frame;
  renderer.render(X_MS, 1, 0, frame);
  SimulatedDetectorParams p;
  p.miss_probability = 0.0;
  p.false_positives_per_frame = 0.0;
  const SimulatedDetector det(scene, sonar, p);
  std::vector<Detection> out;
  det.detect(input(frame, X_MS, 0), out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].source_asset, 0);
  const Obb label = projectObb(X_MS, scene.assets[0].pose(), scene.assets[0].footprint_m, ProjectionModel(sonar));
  EXPECT_LT((out[0].center_px - label.center).norm(), 5 * 3.0);
  const SimulatedPlaceRecognizer rec(scene, sonar, SimulatedPlaceParams{});
  EXPECT_EQ(rec.recognize(input(frame, X_MS, 0)).true_class,
            regionClassId(0, placeRegion(X_MS.translation(), scene.assets[0].pose())));
}

TEST(SimulatedPerception, PrecomputedPixelCountsAreUsed) {
  const Scene scene = testScene();
  const SonarConfig sonar;
  SimulatedDetectorParams p;
  p.miss_probability = 0.0;
  p.false_positives_per_frame = 0.0;
  const SimulatedDetector det(scene, sonar, p);
  const SonarFrame f = frameShowing(0, 400);
  PerceptionInput in = input(f, sonarSeeingAsset0(sonar), 0);
  std::vector<Detection> out;
  det.detect(in, out);
  EXPECT_EQ(out.size(), 1u);
  // The caller's counts replace the pass over the map (here: claiming asset 0 is invisible).
  const std::vector<long> none(scene.assets.size(), 0);
  in.asset_pixels = &none;
  det.detect(in, out);
  EXPECT_TRUE(out.empty());
  const SimulatedPlaceRecognizer rec(scene, sonar, SimulatedPlaceParams{});
  EXPECT_EQ(rec.recognize(in).true_class, kNoneClass);
}

TEST(PerceptionYaml, ReadsKeysAndRejectsBadOnes) {
  const SimulatedDetectorParams d = parseSimulatedDetectorParams(
      YAML::Load("{center_noise_px: 2.5, angle_noise_deg: 3, miss_probability: 0.2}"), "f.yaml: detector");
  EXPECT_DOUBLE_EQ(d.center_noise_px, 2.5);
  EXPECT_NEAR(d.angle_noise_rad, degToRad(3.0), 1e-15);
  EXPECT_DOUBLE_EQ(d.miss_probability, 0.2);
  auto message = [](auto fn) {
    try {
      fn();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] {
              parseSimulatedDetectorParams(YAML::Load("{miss_probability: 1.5}"), "f.yaml: detector");
            }).find("detector.miss_probability"),
            std::string::npos);
  EXPECT_NE(message([] {
              parseSimulatedDetectorParams(YAML::Load("{pixel_noise: 1}"), "f.yaml: detector");
            }).find("pixel_noise"),
            std::string::npos);
  EXPECT_NE(message([] {
              parseSimulatedPlaceParams(YAML::Load("{none_probability: .nan}"), "f.yaml: place");
            }).find("none_probability"),
            std::string::npos);
}

}  // namespace
}  // namespace flsim
