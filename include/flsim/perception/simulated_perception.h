#pragma once
// Simulated perception: what a detector and a place classifier trained on flsim's labels would
// output, produced from each rendered frame and the true pose. An asset is detectable only if
// the frame's instance map shows it (>= min_pixels echo pixels); its box is its label (the OBB
// from pose, projectObb from the true sonar pose) perturbed by a documented error model; the
// region is the frame's label (regionClassOfFrame) with confusions. Every random number is a
// hash of (seed, frame index, asset, draw), so a frame's output does not depend on the order
// frames are processed in, the thread count, or the other assets. Defaults are those of a
// trained YOLO on sonar data, not a perfect oracle (docs/mission.md).
#include <cstdint>
#include <string>
#include <vector>

#include "flsim/perception/asset_detector.h"
#include "flsim/perception/place_recognizer.h"
#include "flsim/scene/scene.h"
#include "flsim/sonar/projection.h"

namespace flsim {

/// Error model of the simulated asset detector.
struct SimulatedDetectorParams {
  long min_pixels{30};                     // [px] echo pixels needed to see an asset, >= 1
  double miss_probability{0.10};           // [-] a visible asset is not detected, in [0, 1]
  double center_noise_px{3.0};             // [px] Gaussian std of the box centre, per axis
  double angle_noise_rad{degToRad(4.0)};   // [rad] Gaussian std of the box angle
  double size_noise{0.10};                 // [-] relative Gaussian std of the box sides
  double class_confusion{0.02};            // [-] the class is replaced by another one, in [0, 1]
  double false_positives_per_frame{0.05};  // [-] Poisson mean of spurious boxes per frame, >= 0
  // Spurious boxes: uniform over the fan area, random class and angle, sides uniform in
  // [false_positive_min_px, false_positive_max_px], scores uniform in [0.25, 0.55].
  double false_positive_min_px{15.0};  // [px] > 0
  double false_positive_max_px{60.0};  // [px] >= false_positive_min_px
  uint64_t seed{1};

  /// Throws Error("<where>.<field>: ...") for the first impossible value.
  void validate(const std::string& where) const;
};

/// Error model of the simulated place recogniser.
struct SimulatedPlaceParams {
  long min_pixels{30};                    // [px] the frame rule's pixel threshold, >= 1
  double wrong_region_probability{0.05};  // [-] another region of the same asset, in [0, 1]
  double none_probability{0.03};          // [-] "none" although an asset is in view, in [0, 1]
  double false_region_probability{0.02};  // [-] a random region when nothing is in view
  uint64_t seed{2};

  void validate(const std::string& where) const;
};

/// The simulated detector. Holds a reference to the scene (the model), which must outlive it.
class SimulatedDetector final : public AssetDetector {
 public:
  SimulatedDetector(const Scene& scene, const SonarConfig& sonar, SimulatedDetectorParams params);
  void detect(const PerceptionInput& input, std::vector<Detection>& out) const override;
  const std::vector<std::string>& classNames() const override { return class_names_; }
  const SimulatedDetectorParams& params() const { return params_; }

 private:
  const Scene& scene_;
  ProjectionModel projection_;
  SimulatedDetectorParams params_;
  std::vector<std::string> class_names_;
  std::vector<int> asset_class_;
};

/// The simulated place recogniser. Holds a reference to the scene.
class SimulatedPlaceRecognizer final : public PlaceRecognizer {
 public:
  SimulatedPlaceRecognizer(const Scene& scene, const SonarConfig& sonar, SimulatedPlaceParams params);
  PlaceRecognition recognize(const PerceptionInput& input) const override;
  const SimulatedPlaceParams& params() const { return params_; }

 private:
  const Scene& scene_;
  double max_range_m_;
  SimulatedPlaceParams params_;
};

}  // namespace flsim
