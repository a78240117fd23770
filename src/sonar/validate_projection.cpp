#include "flsim/sonar/validate_projection.h"

#include <algorithm>
#include <cmath>

#include "flsim/scene/ray_scene.h"
#include "flsim/sonar/renderer.h"

namespace flsim {

ProjectionValidation validateProjection(const SonarConfig& base, const ProjectionValidationOptions& opt) {
  SonarConfig config = base;
  config.imaging.speckle = SpeckleModel::kOff;
  config.imaging.noise = false;
  config.subbeam_rays = std::max(config.subbeam_rays, opt.subbeam_rays);
  config.validate();
  const ProjectionModel model(config);

  ProjectionValidation result;
  SonarFrame frame;
  const Isometry3 X_MS = Isometry3::Identity();  // the sonar frame is the map frame here
  const double r0 = config.min_range_m + 1.0, r1 = 0.95 * config.max_range_m;
  for (int i = 0; i < opt.ranges; ++i) {
    const double R = opt.ranges == 1 ? 0.5 * (r0 + r1) : r0 + (r1 - r0) * i / (opt.ranges - 1);
    for (int j = 0; j < opt.azimuths; ++j) {
      const double th = opt.azimuths == 1 ? 0.0 : model.half_fov * 0.95 * (2.0 * j / (opt.azimuths - 1) - 1.0);
      Scene scene;
      scene.description.seabed.depth_m = 10.0 * config.max_range_m;  // out of reach
      scene.description.seabed.roughness = 0.0;
      const double half_h = R * std::tan(model.half_aperture) + 0.5;
      AssetSpec spec;
      spec.name = "pole";
      spec.pose.x = R * std::cos(th);
      spec.pose.y = R * std::sin(th);
      spec.pose.z = -half_h;
      addAsset(scene, spec, makeCylinderMesh(opt.pole_radius_m, 2.0 * half_h, 16), Material{0.9, 0.0, 0.3});
      const RayScene rays(scene);
      const SonarRenderer renderer(rays, config, scene.description.water, 0.0);
      renderer.render(X_MS, 1, 0, frame);
      renderer.formFanIntensity(frame);

      ProjectionTarget t;
      t.range_m = R;
      t.azimuth_rad = th;
      t.expected_px = polarToPixel(model, R - opt.pole_radius_m, th);
      double sw = 0.0, su = 0.0, sv = 0.0;
      for (int v = 0; v < frame.height; ++v)
        for (int u = 0; u < frame.width; ++u) {
          const size_t p = size_t(v) * frame.width + u;
          if (frame.fan_instance[p] != assetInstance(0)) continue;
          const double w = frame.fan_intensity[p];
          sw += w, su += w * (u + 0.5), sv += w * (v + 0.5);
          ++t.pixels;
        }
      if (t.pixels > 0 && sw > 0.0) {
        t.measured_px = Vector2(su / sw, sv / sw);
        t.error_px = (t.measured_px - t.expected_px).norm();
      } else {
        t.error_px = std::numeric_limits<double>::infinity();
        ++result.missed;
      }
      result.targets.push_back(t);
    }
  }
  std::vector<double> errors;
  for (const auto& t : result.targets) errors.push_back(t.error_px);
  std::sort(errors.begin(), errors.end());
  if (!errors.empty()) {
    const size_t n = errors.size();
    result.median_error_px = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
    result.max_error_px = errors.back();
  }
  return result;
}

}  // namespace flsim
