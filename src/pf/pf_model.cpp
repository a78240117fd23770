#include "flsim/pf/pf_model.h"

#include <cmath>

#include "flsim/util/error.h"

namespace flsim {

PfModel::PfModel(std::vector<MapAsset> assets, const ProjectionModel& projection, const Isometry3& X_BS,
                 PfParams params)
    : assets_(std::move(assets)), projection_(projection), X_BS_(X_BS), params_(std::move(params)) {
  params_.validate("pf");
  require(!assets_.empty(), "pf map: no assets (the filter needs at least one asset pose)");
  require(projection_.width > 0 && projection_.height > 0 && projection_.max_range > projection_.min_range &&
              projection_.beta_u > 0 && projection_.beta_v > 0,
          "pf: invalid sonar projection model");
  require(X_BS_.matrix().allFinite(), "pf: sonar mount X_BS is not finite");
  int max_class = -1;
  for (size_t j = 0; j < assets_.size(); ++j) {
    const MapAsset& a = assets_[j];
    const std::string where = "pf map: assets[" + std::to_string(j) + "] (" + a.name + ")";
    require(a.X_MA.matrix().allFinite(), where + ": pose is not finite");
    require(std::isfinite(a.footprint_m.x()) && std::isfinite(a.footprint_m.y()) && a.footprint_m.x() > 0 &&
                a.footprint_m.y() > 0,
            where + ": footprint must be positive, got " + formatNumber(a.footprint_m.x()) + " x " +
                formatNumber(a.footprint_m.y()));
    require(a.class_id >= 0, where + ": class id must be >= 0, got " + std::to_string(a.class_id));
    max_class = std::max(max_class, a.class_id);
    const Vector3 t = a.X_MA.translation();
    const Vector3 e = a.X_MA.linear().col(0);
    const Eigen::Matrix3d& R = a.X_MA.linear();
    se2_.push_back({t.x(), t.y(), t.z(), e.x(), e.y(), e.z(), R(0, 0), R(1, 0), R(0, 1), R(1, 1)});
  }
  by_class_.resize(size_t(max_class + 1));
  for (size_t j = 0; j < assets_.size(); ++j) by_class_[size_t(assets_[j].class_id)].push_back(int(j));

  const Eigen::Matrix3d R_SB = X_BS_.linear().transpose();
  const Vector3 k = R_SB * X_BS_.translation();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) mount_.r[3 * r + c] = R_SB(r, c);
  mount_.k[0] = k.x(), mount_.k[1] = k.y(), mount_.k[2] = k.z();
  mount_.tx = X_BS_.translation().x();
  mount_.ty = X_BS_.translation().y();
  mount_.cos_half_fov = std::cos(projection_.half_fov);
}

const std::vector<int>& PfModel::assetsOfClass(int class_id) const {
  if (class_id < 0 || size_t(class_id) >= by_class_.size()) return none_;
  return by_class_[size_t(class_id)];
}

}  // namespace flsim
