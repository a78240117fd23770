#pragma once
// A mission rendered once for many runs. Simulated perception reads from a frame only the echo
// pixel count of each asset in its instance map (labels::assetPixelCounts) besides the true
// pose, and the instance map depends on the sonar pose alone: not on the speckle seed, the
// run's seed, the filter or the observation set. The ground truth does not depend on the seed
// either. So the per-frame counts of one render serve every (mode, method, seed) of a mission,
// which removes rendering (~90 % of a run's wall time) from all runs but the first.
#include <vector>

#include "flsim/mission/mission_setup.h"

namespace flsim {

/// Per-frame echo pixel counts of a mission's assets, in runMission's frame order.
struct MissionFrames {
  /// [frame][asset]: fan pixels of instance 2 + asset (assetPixelCounts); all zeros for frames
  /// in which no asset can appear (runMission does not render those either).
  std::vector<std::vector<long>> asset_pixels;
  size_t frames_rendered{0};
  double render_time_s{0.0};  // [s] wall time of renderMissionFrames (not part of any result)
};

/// The sonar pose X_MS of every sonar frame of the mission (the truth at frame f's INS sample,
/// times the mount), as runMission computes it.
std::vector<Isometry3> missionSonarPoses(const MissionSetup& setup);

/// True when some asset of the scene can show pixels in a frame seen from X_MS: its bounding
/// sphere (assetRadii) meets the volume the sonar's rays sweep, that is the slant range R_max,
/// the azimuth wedge |theta| <= FoV/2 plus one beam spacing and the elevation band
/// |phi| <= aperture/2 (runMission's render rule). Each test is exact for its own set, so the
/// rule is conservative: it never skips a frame in which a ray could hit an asset.
bool assetsCanAppear(const MissionSetup& setup, const Isometry3& X_MS);

/// Renders every frame of the mission in which an asset can appear (frames in parallel, TBB)
/// and keeps the asset pixel counts. The counts do not depend on the thread count.
MissionFrames renderMissionFrames(const MissionSetup& setup);

}  // namespace flsim
