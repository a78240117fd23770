#pragma once
// The particle filter's model (immutable): the sparse map of asset poses and footprints with
// their detector classes, the sonar projection and mount, and the parameters. Everything the
// per-particle loops need is precomputed here once, as plain numbers.
#include <string>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/pf/pf_params.h"
#include "flsim/sonar/projection.h"

namespace flsim {

/// One asset of the map (paper: the set of poses jL). Index j in PfModel::assets() is the
/// asset's scene index, which is what region classes (1 + 4 j + r) refer to.
struct MapAsset {
  std::string name;
  Isometry3 X_MA{Isometry3::Identity()};  // asset frame in the map frame
  Vector2 footprint_m{0.0, 0.0};          // [m] x, y extent in the asset frame
  int class_id{0};                        // detector class id, >= 0 (assets may share one)
};

/// Per-asset constants of the SE(2) projection fast path (see se2_projection.h).
struct Se2Asset {
  double px, py, pz;  // [m] asset origin in M
  double ex, ey, ez;  // asset x axis in M (first column of R_MA)
  // p_A (x, y) = (r00 dx + r10 dy, r01 dx + r11 dy) for d = p_M - origin: the region test of
  // labels::placeRegion2, with the same matrix entries.
  double r00, r10, r01, r11;
};

/// The sonar mount as the fast path needs it: R_SB = R_BS^T (row-major) and k = R_SB t_BS.
struct Se2Mount {
  double r[9];
  double k[3];
  double tx, ty;        // [m] t_BS x, y (the sonar position in the body frame, for regions)
  double cos_half_fov;  // cos(FoV / 2): the azimuth test without atan2
};

/// The filter model. Immutable after construction; functions take it by const reference.
class PfModel {
 public:
  /// Throws Error naming the field for invalid parameters, an empty map, a negative class id,
  /// a non-finite pose or a non-positive footprint. `X_BS` is the sonar mount.
  PfModel(std::vector<MapAsset> assets, const ProjectionModel& projection, const Isometry3& X_BS, PfParams params);

  const std::vector<MapAsset>& assets() const { return assets_; }
  const ProjectionModel& projection() const { return projection_; }
  const Isometry3& mount() const { return X_BS_; }
  const PfParams& params() const { return params_; }

  const std::vector<Se2Asset>& se2Assets() const { return se2_; }
  const Se2Mount& se2Mount() const { return mount_; }
  /// Indices of the assets of detector class `class_id` (empty for an unknown class).
  const std::vector<int>& assetsOfClass(int class_id) const;

 private:
  std::vector<MapAsset> assets_;
  ProjectionModel projection_;
  Isometry3 X_BS_;
  PfParams params_;
  std::vector<Se2Asset> se2_;
  Se2Mount mount_{};
  std::vector<std::vector<int>> by_class_;
  std::vector<int> none_;
};

}  // namespace flsim
