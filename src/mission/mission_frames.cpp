#include "flsim/mission/mission_frames.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "flsim/labels/obb_from_pixels.h"

namespace flsim {

std::vector<Isometry3> missionSonarPoses(const MissionSetup& setup) {
  const Trajectory& truth = setup.truth();
  std::vector<Isometry3> poses;
  if (truth.samples.empty()) return poses;
  const size_t per_frame = size_t(setup.mission().insSamplesPerSonarFrame());
  const size_t n_frames = (truth.samples.size() - 1) / per_frame + 1;
  const Isometry3 X_BS = setup.sonar().mountPose();
  poses.reserve(n_frames);
  for (size_t f = 0; f < n_frames; ++f) {
    const TrajectorySample& gt = truth.samples[f * per_frame];
    poses.push_back(gt.pose.toIsometry(gt.z) * X_BS);
  }
  return poses;
}

namespace {

// Distance from q to the 2D wedge |atan2(y, x)| <= half (half < pi/2, apex at the origin).
double distanceToWedge(const Vector2& q, double half) {
  if (std::abs(std::atan2(q.y(), q.x())) <= half) return 0.0;
  const Vector2 edge(std::cos(half), q.y() >= 0.0 ? std::sin(half) : -std::sin(half));
  const double t = q.dot(edge);
  return t <= 0.0 ? q.norm() : (q - t * edge).norm();
}

}  // namespace

bool assetsCanAppear(const MissionSetup& setup, const Isometry3& X_MS) {
  const Scene& scene = setup.scene();
  const SonarConfig& sonar = setup.sonar();
  const Isometry3 X_SM = X_MS.inverse();
  // Rays reach half a beam width beyond the outer bearings; one full spacing is a safe margin.
  const std::vector<double>& bearings = setup.renderer().bearings();
  const double spacing = bearings.size() > 1 ? (bearings.back() - bearings.front()) / double(bearings.size() - 1)
                                             : sonar.horizontal_fov_rad;
  const double half_fov = std::min(0.5 * sonar.horizontal_fov_rad + spacing, 0.5 * kPi - 1e-6);
  const double half_aperture = 0.5 * sonar.vertical_aperture_rad;
  for (size_t j = 0; j < scene.assets.size(); ++j) {
    const Vector3 c = X_SM * scene.assets[j].pose().translation();
    const double rho = setup.assetRadii()[j], d = c.norm();
    if (d > sonar.max_range_m + rho) continue;  // beyond the slant range
    if (d <= rho) return true;                   // the sonar is inside the sphere
    if (distanceToWedge(Vector2(c.x(), c.y()), half_fov) > rho) continue;
    // Elevation band |phi| <= a: a point at elevation phi > a lies d sin(phi - a) from it.
    const double phi = std::atan2(std::abs(c.z()), std::hypot(c.x(), c.y()));
    if (phi > half_aperture && d * std::sin(std::min(phi - half_aperture, 0.5 * kPi)) > rho) continue;
    return true;
  }
  return false;
}

MissionFrames renderMissionFrames(const MissionSetup& setup) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Isometry3> poses = missionSonarPoses(setup);
  const size_t assets = setup.scene().assets.size();
  MissionFrames out;
  out.asset_pixels.assign(poses.size(), std::vector<long>(assets, 0));
  std::vector<char> rendered(poses.size(), 0);
  tbb::enumerable_thread_specific<SonarFrame> frames;
  // One frame per task: the renderer splits a frame over beams too, and nested TBB loops share
  // the one pool. A thread waiting for its frame's beams must not take another pose meanwhile:
  // it would render that one into the same thread's frame, under the first (isolation keeps it
  // to the tasks of its own render). The speckle seed is irrelevant to the instance map (see
  // the header).
  tbb::parallel_for(tbb::blocked_range<size_t>(0, poses.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    SonarFrame& frame = frames.local();
    for (size_t f = r.begin(); f < r.end(); ++f) {
      if (!assetsCanAppear(setup, poses[f])) continue;
      tbb::this_task_arena::isolate([&] { setup.renderer().render(poses[f], 0, f, frame); });
      out.asset_pixels[f] = assetPixelCounts(frame, assets);
      rendered[f] = 1;
    }
  });
  for (char r : rendered) out.frames_rendered += size_t(r);
  out.render_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace flsim
