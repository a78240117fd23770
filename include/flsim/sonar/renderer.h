#pragma once
// The Embree ray-cast FLS renderer. Construction precomputes everything that depends only on
// the model (ray directions in S, elevation weights, loss and TVG tables, the azimuth kernel,
// the fan remap); render() is then a pure function of (sonar pose, seed, frame index) writing
// into caller-owned SonarFrame state. Work is split over sectors of beams with TBB (see
// StagePipeline); every random number is a hash of its keys, so the output is bit-identical
// for any thread count.
#include <cstdint>
#include <vector>

#include "flsim/scene/ray_scene.h"
#include "flsim/scene/scene_description.h"
#include "flsim/sonar/fan_remap.h"
#include "flsim/sonar/projection.h"
#include "flsim/sonar/sonar_config.h"
#include "flsim/sonar/sonar_frame.h"
#include "flsim/util/aligned_vector.h"
#include "flsim/util/stage_pipeline.h"

namespace flsim {

class SonarRenderer {
 public:
  /// `config` must be valid (validate() is called). `water` gives absorption at the sonar's
  /// frequency; `depth_m` the depth it is evaluated at.
  SonarRenderer(const RayScene& scene, const SonarConfig& config, const WaterSpec& water, double depth_m);

  /// Time of each stage of render(), added to by every call given one [s]. The stages overlap
  /// (a sector starts its next stage when its inputs are ready): each is the time the threads
  /// spent in it, averaged over the threads, so together they make up the frame.
  struct StageTimes {
    double form_s{0.0};    // casting, shading and echo deposit (and the sector sums)
    double leak_s{0.0};    // azimuth leakage, noise, TVG and compression
    double gather_s{0.0};  // the fan images and their ground truth
  };

  /// Renders the frame seen from X_MS (the sonar frame in the map frame): every output array of
  /// SonarFrame, the range maps only if frame.with_ranges.
  /// `seed` fixes the speckle of the scene; `frame_index` the per-frame noise. With `times`,
  /// each stage's wall time is added to it (the output does not change).
  void render(const Isometry3& X_MS, uint64_t seed, uint64_t frame_index, SonarFrame& frame,
              StageTimes* times = nullptr) const;

  /// The benchmark baseline: casts exactly the rays render() casts, the same way, and does no
  /// image formation. Returns the number of hits (so the work cannot be optimised away).
  long castOnly(const Isometry3& X_MS) const;

  /// For tests of the vector path that fills each beam's hit table (AVX-512): while on, every
  /// renderer fills it hit by hit instead, the definition the vector path must equal.
  static void setScalarHitTableForTesting(bool on);

  /// Bilinear fan image of the linear intensity of `frame` (into frame.fan_intensity).
  void formFanIntensity(SonarFrame& frame) const;

  const SonarConfig& config() const { return config_; }
  const ProjectionModel& projection() const { return projection_; }
  const std::vector<double>& bearings() const { return bearings_; }
  const FanRemap& fanRemap() const { return remap_; }
  double absorptionDbPerM() const { return absorption_db_per_m_; }

 private:
  /// Casts the beam's rays as 16-ray packets; after each, on_packet(first ray, rays in the
  /// packet, the packet with its hits[, the packet's rays' tangents in the map frame, for a
  /// callback that takes them]).
  struct PacketTangents;
  template <typename PacketFn>
  void castBeam(int beam, const Eigen::Matrix3f& R_MS, const Eigen::Vector3f& origin, PacketFn&& on_packet) const;
  /// Forms the beam's echo, instance and range rows in `f`, and adds its echo to `sector_sum`
  /// (bins_ floats, its sector's sum over beams) unless that is null.
  void formBeam(int beam, const Eigen::Matrix3f& R_MS, const Eigen::Vector3f& origin, uint64_t seed,
                uint64_t frame_index, SonarFrame& f, float* sector_sum) const;
  void leakAndCompress(int beam_begin, int beam_end, uint64_t seed, uint64_t frame_index, SonarFrame& f) const;

  const RayScene& scene_;
  SonarConfig config_;
  ProjectionModel projection_;
  std::vector<double> bearings_;
  int bins_{0};
  int rays_per_beam_{0};
  double absorption_db_per_m_{0.0};

  // Ray table; directions in S. A beam's rays are ray = sub * elevation_rays + k, at the bearing
  // theta of sub-beam `sub` and the elevation phi of k: the direction is cos(phi) h + sin(phi) z
  // and the elevation tangent -sin(phi) h + cos(phi) z, with h = (cos theta, sin theta, 0) the
  // sub-beam's horizontal direction and z the sonar's up axis. So the table is separable: what
  // depends on the elevation is [ray], the same for every beam (it stays in L1), and the
  // horizontal directions are [beam][sub]. (Directions and tangents by [beam][ray] were 512 KB
  // that every frame read back from beyond L2, its own arrays having pushed them out.) On cache
  // lines, like the per-bin tables: a packet's 16 rays are one line of each.
  AlignedVector<float> cos_el_, sin_el_;  // [ray] cos(phi), sin(phi)
  AlignedVector<float> ray_weight_;       // [ray] elevation pattern x solid angle share
  AlignedVector<float> hx_, hy_;          // [beam][sub] cos(theta), sin(theta)
  // Per ray of a beam (in ray order): bit 0 set on the first ray of its elevation column, bit 1
  // on the last, so the deposit knows which neighbours exist without a division per hit.
  std::vector<uint8_t> ray_column_edge_;
  std::vector<float> beam_dtheta_;                    // [rad] azimuth extent of one sub-beam ray per beam
  float dphi_{0.0f};                                  // [rad] elevation extent of one ray

  AlignedVector<float> loss_;  // per bin: spreading and absorption (1 when off)
  AlignedVector<float> tvg_;   // per bin: time-varied gain (1 when off, 0 below min range)
  std::vector<float> kernel_;  // azimuth main lobe taps, centred; size 2K + 1
  float sidelobe_floor_{0.0f};
  std::vector<uint8_t> compress_lut_;  // normalised dB -> 8 bit (gamma)
  std::vector<int> sector_begin_;      // first beam of each sector (and the beam count)
  FanRemap remap_;
  StagePipeline pipeline_;  // the stages of render() over the sectors
};

}  // namespace flsim
