#include "flsim/perception/simulated_perception.h"

#include <algorithm>
#include <cmath>

#include "flsim/labels/obb_from_pixels.h"
#include "flsim/labels/place_region.h"
#include "flsim/perception/detector_classes.h"
#include "flsim/util/error.h"
#include "flsim/util/hash.h"

namespace flsim {
namespace {

// A counter-based stream: draw k is a hash of (key, k).
class Stream {
 public:
  explicit Stream(uint64_t key) : key_(key) {}
  double uniform() { return double(hashKeys(key_, counter_++) >> 11) * (1.0 / 9007199254740992.0); }
  double normal() {
    const double u1 = (double(hashKeys(key_, counter_++) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * uniform());
  }
  /// Uniform integer in [0, n).
  int below(int n) { return std::min(n - 1, int(uniform() * n)); }
  /// Poisson(mean) by inversion (means here are small).
  int poisson(double mean) {
    const double limit = std::exp(-mean);
    double p = uniform();
    int k = 0;
    while (p > limit && k < 1000) {
      p *= uniform();
      ++k;
    }
    return k;
  }

 private:
  uint64_t key_;
  uint64_t counter_{0};
};

void probability(double v, const std::string& where, const char* field) {
  require(std::isfinite(v) && v >= 0.0 && v <= 1.0,
          where + "." + field + ": must be a probability in [0, 1], got " + formatNumber(v));
}
void nonNegative(double v, const std::string& where, const char* field) {
  require(std::isfinite(v) && v >= 0.0, where + "." + field + ": must be a finite number >= 0, got " + formatNumber(v));
}

// Wraps a box angle to [-pi/2, pi/2) (a box is the same after a half turn).
double wrapHalfTurn(double a) {
  a = std::fmod(a + kPi / 2, kPi);
  if (a < 0) a += kPi;
  return a - kPi / 2;
}

const SonarFrame& frameOf(const PerceptionInput& in, const char* who) {
  require(in.frame != nullptr, std::string(who) + ": no frame given");
  return *in.frame;
}

// The frame's echo pixels per asset: the caller's counts when given, else one pass here.
std::vector<long> pixelCounts(const PerceptionInput& in, const SonarFrame& frame, size_t assets) {
  if (in.asset_pixels && in.asset_pixels->size() == assets) return *in.asset_pixels;
  return assetPixelCounts(frame, assets);
}

// Stream keys: detector and recogniser streams never coincide, whatever the seeds.
constexpr uint64_t kDetectorStream = 0x5ad0;
constexpr uint64_t kPlaceStream = 0x9ec0;

}  // namespace

void SimulatedDetectorParams::validate(const std::string& where) const {
  require(min_pixels >= 1, where + ".min_pixels: must be >= 1, got " + std::to_string(min_pixels));
  probability(miss_probability, where, "miss_probability");
  nonNegative(center_noise_px, where, "center_noise_px");
  nonNegative(angle_noise_rad, where, "angle_noise_rad");
  nonNegative(size_noise, where, "size_noise");
  probability(class_confusion, where, "class_confusion");
  nonNegative(false_positives_per_frame, where, "false_positives_per_frame");
  require(false_positives_per_frame <= 100.0,
          where + ".false_positives_per_frame: must be <= 100, got " + formatNumber(false_positives_per_frame));
  require(std::isfinite(false_positive_min_px) && false_positive_min_px > 0.0,
          where + ".false_positive_min_px: must be > 0, got " + formatNumber(false_positive_min_px));
  require(
      std::isfinite(false_positive_max_px) && false_positive_max_px >= false_positive_min_px,
      where + ".false_positive_max_px: must be >= false_positive_min_px, got " + formatNumber(false_positive_max_px));
}

void SimulatedPlaceParams::validate(const std::string& where) const {
  require(min_pixels >= 1, where + ".min_pixels: must be >= 1, got " + std::to_string(min_pixels));
  probability(wrong_region_probability, where, "wrong_region_probability");
  probability(none_probability, where, "none_probability");
  probability(false_region_probability, where, "false_region_probability");
  require(wrong_region_probability + none_probability <= 1.0,
          where + ": wrong_region_probability + none_probability must be <= 1");
}

SimulatedDetector::SimulatedDetector(const Scene& scene, const SonarConfig& sonar, SimulatedDetectorParams params)
    : scene_(scene),
      projection_(sonar),
      params_(params),
      class_names_(detectorClassNames(scene)),
      asset_class_(assetDetectorClasses(scene)) {
  params_.validate("detector");
}

void SimulatedDetector::detect(const PerceptionInput& in, std::vector<Detection>& out) const {
  const SonarFrame& frame = frameOf(in, "simulated detector");
  out.clear();
  const std::vector<long> pixels = pixelCounts(in, frame, scene_.assets.size());
  const SimulatedDetectorParams& p = params_;
  const int classes = int(class_names_.size());
  const double w = projection_.width, h = projection_.height;
  for (size_t j = 0; j < scene_.assets.size(); ++j) {
    if (pixels[j] < p.min_pixels) continue;
    const AssetModel& asset = scene_.assets[j];
    const Obb label = projectObb(in.X_MS_true, asset.pose(), asset.footprint_m, projection_);
    // The label's centre is the projected asset origin; when that lies outside the fan the
    // trained detector sees a clipped box around other pixels, which this model does not
    // pretend to reproduce: no detection.
    if (!label.in_view) continue;
    Stream rng(hashKeys(p.seed, kDetectorStream, in.frame_index, j + 1));
    if (rng.uniform() < p.miss_probability) continue;
    Detection d;
    d.source_asset = int(j);
    d.class_id = asset_class_[j];
    if (classes > 1 && rng.uniform() < p.class_confusion) {
      const int other = rng.below(classes - 1);
      d.class_id = other >= d.class_id ? other + 1 : other;
    }
    d.center_px = label.center + p.center_noise_px * Vector2(rng.normal(), rng.normal());
    d.center_px.x() = std::clamp(d.center_px.x(), 0.0, w);
    d.center_px.y() = std::clamp(d.center_px.y(), 0.0, h);
    d.angle_rad = wrapHalfTurn(label.angle + p.angle_noise_rad * rng.normal());
    d.size_px = Vector2(label.size.x() * std::max(0.2, 1.0 + p.size_noise * rng.normal()),
                        label.size.y() * std::max(0.2, 1.0 + p.size_noise * rng.normal()));
    // Confidence grows with how much of the asset the frame shows.
    d.score = std::clamp(0.5 + 0.45 * (1.0 - std::exp(-double(pixels[j]) / 300.0)) + 0.03 * rng.normal(), 0.0, 1.0);
    out.push_back(d);
  }
  // False positives: speckle blobs and seabed features the network mistakes for assets.
  Stream fp(hashKeys(p.seed, kDetectorStream, in.frame_index, 0));
  const int n_fp = p.false_positives_per_frame > 0.0 ? fp.poisson(p.false_positives_per_frame) : 0;
  for (int k = 0; k < n_fp; ++k) {
    Detection d;
    const double r2min = projection_.min_range * projection_.min_range,
                 r2max = projection_.max_range * projection_.max_range;
    const double r = std::sqrt(r2min + (r2max - r2min) * fp.uniform());  // uniform over the fan area
    const double th = projection_.half_fov * (2.0 * fp.uniform() - 1.0);
    d.center_px = polarToPixel(projection_, r, th);
    d.class_id = fp.below(std::max(1, classes));
    d.angle_rad = kPi * fp.uniform() - kPi / 2;
    const double span = p.false_positive_max_px - p.false_positive_min_px;
    d.size_px = Vector2(p.false_positive_min_px + span * fp.uniform(), p.false_positive_min_px + span * fp.uniform());
    d.score = 0.25 + 0.30 * fp.uniform();
    d.source_asset = -1;
    out.push_back(d);
  }
}

SimulatedPlaceRecognizer::SimulatedPlaceRecognizer(const Scene& scene, const SonarConfig& sonar,
                                                   SimulatedPlaceParams params)
    : scene_(scene), max_range_m_(sonar.max_range_m), params_(params) {
  params_.validate("place_recognizer");
}

PlaceRecognition SimulatedPlaceRecognizer::recognize(const PerceptionInput& in) const {
  const SonarFrame& frame = frameOf(in, "simulated place recognizer");
  const std::vector<long> pixels = pixelCounts(in, frame, scene_.assets.size());
  const int truth = regionClassOfFrame(scene_, in.X_MS_true, pixels, params_.min_pixels, max_range_m_);
  Stream rng(hashKeys(params_.seed, kPlaceStream, in.frame_index));
  PlaceRecognition r;
  r.true_class = truth;
  r.region_class = truth;
  const double u = rng.uniform();
  if (truth == kNoneClass) {
    if (!scene_.assets.empty() && u < params_.false_region_probability)
      r.region_class = 1 + rng.below(numRegionClasses(scene_.assets.size()) - 1);
  } else if (u < params_.none_probability) {
    r.region_class = kNoneClass;
  } else if (u < params_.none_probability + params_.wrong_region_probability) {
    const size_t j = regionClassAsset(truth);
    const int region = (regionClassRegion(truth) + 1 + rng.below(3)) % 4;
    r.region_class = regionClassId(j, region);
  }
  r.score = 0.6 + 0.39 * rng.uniform();
  return r;
}

}  // namespace flsim
