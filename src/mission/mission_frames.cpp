#include "flsim/mission/mission_frames.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <chrono>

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

bool assetsCanAppear(const MissionSetup& setup, const Isometry3& X_MS) {
  const Scene& scene = setup.scene();
  const Vector3 p = X_MS.translation();
  for (size_t j = 0; j < scene.assets.size(); ++j) {
    const Vector3 d = scene.assets[j].pose().translation() - p;
    const double reach = setup.sonar().max_range_m + setup.assetRadii()[j];
    if (d.x() * d.x() + d.y() * d.y() <= reach * reach) return true;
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
  // the one pool. The speckle seed is irrelevant to the instance map (see the header).
  tbb::parallel_for(tbb::blocked_range<size_t>(0, poses.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    SonarFrame& frame = frames.local();
    for (size_t f = r.begin(); f < r.end(); ++f) {
      if (!assetsCanAppear(setup, poses[f])) continue;
      setup.renderer().render(poses[f], 0, f, frame);
      out.asset_pixels[f] = assetPixelCounts(frame, assets);
      rendered[f] = 1;
    }
  });
  for (char r : rendered) out.frames_rendered += size_t(r);
  out.render_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace flsim
