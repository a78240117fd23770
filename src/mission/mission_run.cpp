#include "flsim/mission/mission_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "flsim/labels/obb_from_pixels.h"
#include "flsim/nav/dead_reckoning.h"
#include "flsim/nav/ins_model.h"
#include "flsim/perception/simulated_perception.h"
#include "flsim/pf/particle_filter.h"
#include "flsim/pf/particle_init.h"
#include "flsim/util/error.h"
#include "flsim/util/hash.h"

namespace flsim {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Streams derived from the run seed (the INS uses the seed itself, like `flsim trajectory`).
enum SeedStream : uint64_t { kFilterStream = 2, kDetectorStream = 3, kPlaceStream = 4, kSpeckleStream = 5 };

// Frames at which particle snapshots are kept: evenly spaced, first and last included.
std::vector<size_t> snapshotFrames(size_t frames, int count) {
  std::vector<size_t> out;
  if (frames == 0 || count <= 0) return out;
  if (count == 1) return {0};
  for (int i = 0; i < count; ++i) {
    const size_t f = size_t(std::llround(double(i) * double(frames - 1) / double(count - 1)));
    if (out.empty() || out.back() != f) out.push_back(f);
  }
  return out;
}

void computeMetrics(const MissionOptions& o, MissionResult& r) {
  MissionMetrics& m = r.metrics;
  const std::vector<StepRecord>& s = r.steps;
  m.frames = s.size();
  if (s.empty()) return;
  double sum = 0, sum2 = 0, sum_yaw = 0;
  for (const StepRecord& st : s) {
    sum += st.position_error_m;
    sum2 += st.position_error_m * st.position_error_m;
    sum_yaw += std::abs(st.yaw_error_rad);
    m.max_position_error_m = std::max(m.max_position_error_m, st.position_error_m);
    m.dr_max_position_error_m = std::max(m.dr_max_position_error_m, st.dr_position_error_m);
    m.frames_rendered += st.rendered;
    m.detections += size_t(st.detections);
    m.true_detections += size_t(st.true_detections);
    if (st.true_region_class > 0) {
      ++m.region_frames;
      m.region_correct += st.region_class == st.true_region_class;
    }
  }
  m.false_detections = m.detections - m.true_detections;
  const double n = double(s.size());
  m.mean_position_error_m = sum / n;
  m.rmse_position_m = std::sqrt(sum2 / n);
  m.mean_abs_yaw_error_rad = sum_yaw / n;
  m.final_position_error_m = s.back().position_error_m;
  m.final_yaw_error_rad = s.back().yaw_error_rad;
  m.dr_final_position_error_m = s.back().dr_position_error_m;
  // Convergence: walk back from the end while both errors stay within bounds.
  size_t first = s.size();
  while (first > 0 && s[first - 1].position_error_m < o.converged_error_m &&
         std::abs(s[first - 1].yaw_error_rad) < o.converged_yaw_rad)
    --first;
  m.converged = first < s.size();
  if (m.converged) {
    m.convergence_distance_m = s[first].distance_m;
    m.convergence_time_s = s[first].t_s;
    double e = 0, y = 0;
    for (size_t k = first; k < s.size(); ++k) e += s[k].position_error_m, y += std::abs(s[k].yaw_error_rad);
    m.mean_position_error_after_convergence_m = e / double(s.size() - first);
    m.mean_abs_yaw_error_after_convergence_rad = y / double(s.size() - first);
  }
}

}  // namespace

MissionResult runMission(const MissionSetup& setup, const MissionOptions& options, const FrameCallback& on_frame,
                         const MissionFrames* frames) {
  options.validate("run");
  const auto t_start = Clock::now();
  const Mission& mission = setup.mission();
  const Scene& scene = setup.scene();
  const SonarConfig& sonar = setup.sonar();
  const Trajectory& truth = setup.truth();
  require(!truth.samples.empty(), setup.name() + ": the mission's trajectory is empty");
  const uint64_t seed = options.seed;

  MissionResult result;
  result.mission_name = setup.name();
  result.options = options;
  result.particles = options.effectiveParticles();
  result.init_radius_m = options.effectiveInitRadius();
  result.truth = toStampedPoses(truth);

  // Sensors: INS/DVL measurements and the dead reckoning they give.
  const std::vector<InsSample> ins = simulateIns(truth, mission.ins, seed, scene.seabedZ());
  result.dead_reckoning = deadReckon(mission.start, ins);

  // The filter (model: map + sonar + parameters; state: particles + random stream).
  PfParams pf = options.pf;
  if (pf.recovery.enabled && options.recovery_around_start)
    pf.recovery.centre_m = Vector2(mission.start.x, mission.start.y);
  const PfModel model(setup.mapAssets(), ProjectionModel(sonar), sonar.mountPose(), pf);
  PfState state(hashKeys(seed, kFilterStream));
  const Pose2 start = truth.samples.front().pose;
  if (options.mode == RunMode::kLocalization)
    initLocalization(state.particles, result.particles, Vector2(start.x, start.y), result.init_radius_m, state.rng);
  else
    initTracking(state.particles, result.particles, start, result.init_radius_m, options.tracking_yaw_half_width_rad,
                 state.rng);

  // Perception.
  SimulatedDetectorParams dp = options.detector;
  dp.seed = hashKeys(seed, kDetectorStream);
  SimulatedPlaceParams pp = options.place;
  pp.seed = hashKeys(seed, kPlaceStream);
  const SimulatedDetector detector(scene, sonar, dp);
  const SimulatedPlaceRecognizer recognizer(scene, sonar, pp);
  const bool use_prec = options.observations == ObservationSet::kSadPrec;

  // The loop over sonar frames.
  const SonarRenderer& renderer = setup.renderer();
  const int per_frame = mission.insSamplesPerSonarFrame();
  const size_t n_samples = truth.samples.size();
  const size_t n_frames = (n_samples - 1) / size_t(per_frame) + 1;
  const std::vector<size_t> snap_frames = snapshotFrames(n_frames, options.particle_snapshots);
  const Isometry3 X_BS = sonar.mountPose();
  const bool render_all = options.render_all_frames || bool(on_frame);
  const MissionFrames* cache = on_frame ? nullptr : frames;
  if (cache) {
    require(cache->asset_pixels.size() == n_frames,
            setup.name() + ": cached frames: " + std::to_string(cache->asset_pixels.size()) +
                " frames, the mission has " + std::to_string(n_frames));
    for (const std::vector<long>& c : cache->asset_pixels)
      require(c.size() == scene.assets.size(), setup.name() + ": cached frames: wrong asset count");
  }
  SonarFrame frame, empty;
  empty.resize(int(renderer.bearings().size()), sonar.numRangeBins(), sonar.image_width_px, sonar.image_height_px);
  std::fill(empty.fan_instance.begin(), empty.fan_instance.end(), uint16_t(0));
  std::vector<Detection> detections;
  std::vector<long> pixels;
  PfObservation obs;
  PoseEstimate estimate;
  result.steps.reserve(n_frames);
  result.estimate.reserve(n_frames);
  Pose2 increment;  // odometry accumulated since the previous frame
  size_t next_snapshot = 0;
  double t_render = 0, t_perception = 0, t_filter = 0, t_estimate = 0;

  for (size_t f = 0; f < n_frames; ++f) {
    const size_t k = f * size_t(per_frame);
    if (f > 0)
      for (size_t j = k - size_t(per_frame) + 1; j <= k; ++j) increment = increment * ins[j].increment;
    const TrajectorySample& gt = truth.samples[k];
    const Isometry3 X_MS = gt.pose.toIsometry(gt.z) * X_BS;

    // Render (unless no asset can appear in this frame).
    const bool rendered = render_all || assetsCanAppear(setup, X_MS);
    auto t0 = Clock::now();
    if (rendered && !cache) renderer.render(X_MS, hashKeys(seed, kSpeckleStream), f, frame);
    auto t1 = Clock::now();

    // Perceive.
    PerceptionInput in;
    in.frame = rendered && !cache ? &frame : &empty;
    if (cache)
      pixels = cache->asset_pixels[f];
    else
      pixels = assetPixelCounts(*in.frame, scene.assets.size());
    in.asset_pixels = &pixels;
    in.X_MS_true = X_MS;
    in.frame_index = f;
    in.time_s = gt.t_s;
    detector.detect(in, detections);
    const PlaceRecognition place = recognizer.recognize(in);
    auto t2 = Clock::now();

    // Filter.
    obs.detections.clear();
    for (const Detection& d : detections) obs.detections.push_back({d.class_id, d.center_px, d.angle_rad});
    obs.region_class = use_prec ? place.region_class : 0;
    obs.z_m = -ins[k].depth_m;
    const PfUpdateStats stats = updateFilter(model, state, increment, obs);
    increment = Pose2{};
    auto t3 = Clock::now();
    estimateFilter(model, state, estimate);
    auto t4 = Clock::now();
    t_render += seconds(t0, t1);
    t_perception += seconds(t1, t2);
    t_filter += seconds(t2, t3);
    t_estimate += seconds(t3, t4);

    // Record.
    StepRecord st;
    st.frame = f;
    st.t_s = gt.t_s;
    st.distance_m = gt.distance_m;
    st.truth = Pose2{gt.pose.x, gt.pose.y, wrapAngle(gt.pose.yaw)};
    st.estimate = estimate.pose;
    st.dead_reckoning = result.dead_reckoning[k].pose;
    st.position_error_m = std::hypot(st.estimate.x - st.truth.x, st.estimate.y - st.truth.y);
    st.yaw_error_rad = wrapAngle(st.estimate.yaw - st.truth.yaw);
    st.dr_position_error_m = std::hypot(st.dead_reckoning.x - st.truth.x, st.dead_reckoning.y - st.truth.y);
    st.position_std_m = std::sqrt(std::max(0.0, estimate.covariance(0, 0) + estimate.covariance(1, 1)));
    st.ess = stats.ess;
    st.resampled = stats.resampled;
    st.particles = stats.particles;
    st.injected = stats.injected + stats.reset_injected;
    st.clusters = estimate.clusters;
    st.top_mode_weight = estimate.modes.empty() ? 0.0 : estimate.modes.front().weight;
    st.detections = int(detections.size());
    for (const Detection& d : detections) st.true_detections += d.source_asset >= 0;
    st.detections_used = stats.detections_used;
    st.region_class = place.region_class;
    st.true_region_class = place.true_class;
    st.prec_applied = stats.prec_applied;
    st.rendered = rendered;
    result.steps.push_back(st);
    result.estimate.push_back(StampedPose{gt.t_s, estimate.pose, obs.z_m});

    if (next_snapshot < snap_frames.size() && snap_frames[next_snapshot] == f) {
      ParticleSnapshot snap;
      snap.t_s = gt.t_s;
      snap.distance_m = gt.distance_m;
      const ParticleSet& p = state.particles;
      const size_t stride =
          std::max<size_t>(1, (p.size() + options.snapshot_max_particles - 1) / options.snapshot_max_particles);
      for (size_t i = 0; i < p.size(); i += stride) {
        snap.x.push_back(p.x[i]);
        snap.y.push_back(p.y[i]);
        snap.yaw.push_back(p.yaw[i]);
      }
      result.snapshots.push_back(std::move(snap));
      ++next_snapshot;
    }
    if (on_frame) on_frame(FrameView{result.steps.back(), frame, detections, place, X_MS, estimate});
  }

  MissionMetrics& m = result.metrics;
  computeMetrics(options, result);
  m.duration_s = truth.duration();
  m.distance_m = truth.distance();
  m.render_time_s = t_render;
  m.perception_time_s = t_perception;
  m.filter_time_s = t_filter;
  m.estimate_time_s = t_estimate;
  m.mean_update_us = n_frames ? t_filter / double(n_frames) * 1e6 : 0.0;
  m.wall_time_s = seconds(t_start, Clock::now());
  m.mission_realtime_factor = m.wall_time_s > 0 ? m.duration_s / m.wall_time_s : 0.0;
  return result;
}

}  // namespace flsim
