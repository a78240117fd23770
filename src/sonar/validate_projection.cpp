#include "flsim/sonar/validate_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "flsim/scene/ray_scene.h"
#include "flsim/sonar/frame_io.h"
#include "flsim/sonar/renderer.h"
#include "flsim/util/error.h"

namespace flsim {

ProjectionValidation validateProjection(const SonarConfig& base, const ProjectionValidationOptions& opt) {
  require(std::isfinite(opt.sphere_radius_m) && opt.sphere_radius_m > 0.0,
          "validate-projection: the target radius must be > 0 m, got " + formatNumber(opt.sphere_radius_m));
  SonarConfig config = base;
  config.imaging.speckle = SpeckleModel::kOff;
  config.imaging.noise = false;
  config.subbeam_rays = std::max(config.subbeam_rays, opt.subbeam_rays);
  config.elevation_rays = std::max(config.elevation_rays, opt.elevation_rays);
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
      AssetSpec spec;
      spec.name = "target";
      spec.pose.x = R * std::cos(th);
      spec.pose.y = R * std::sin(th);
      addAsset(scene, spec, makeSphereMesh(opt.sphere_radius_m, 24), Material{0.9, 0.0, 0.3});
      const RayScene rays(scene);
      const SonarRenderer renderer(rays, config, scene.description.water, 0.0);
      renderer.render(X_MS, 1, 0, frame);
      renderer.formFanIntensity(frame);

      ProjectionTarget t;
      t.range_m = R;
      t.azimuth_rad = th;
      t.expected_px = polarToPixel(model, R - 0.75 * opt.sphere_radius_m, th);
      double sw = 0.0, su = 0.0, sv = 0.0;
      const int u0 = std::max(0, int(t.expected_px.x() - opt.window_px)),
                u1 = std::min(frame.width, int(t.expected_px.x() + opt.window_px) + 1);
      const int v0 = std::max(0, int(t.expected_px.y() - opt.window_px)),
                v1 = std::min(frame.height, int(t.expected_px.y() + opt.window_px) + 1);
      for (int v = v0; v < v1; ++v)
        for (int u = u0; u < u1; ++u) {
          const Vector2 c(u + 0.5, v + 0.5);
          if ((c - t.expected_px).norm() > opt.window_px) continue;
          const size_t p = size_t(v) * frame.width + u;
          const double w = frame.fan_intensity[p];
          sw += w, su += w * c.x(), sv += w * c.y();
        }
      t.pixels = countInstancePixels(frame, assetInstance(0));
      if (t.pixels > 0 && sw > 0.0) {
        t.measured_px = Vector2(su / sw, sv / sw);
        t.error_px = (t.measured_px - t.expected_px).norm();
      } else {
        t.measured_px = Vector2::Constant(std::numeric_limits<double>::quiet_NaN());
        t.error_px = std::numeric_limits<double>::quiet_NaN();
        ++result.missed;
      }
      result.targets.push_back(t);
    }
  }
  // Over the targets that were seen: a missed one has no error to rank (it fails the check
  // through `missed`).
  std::vector<double> errors;
  for (const auto& t : result.targets)
    if (t.seen()) errors.push_back(t.error_px);
  std::sort(errors.begin(), errors.end());
  if (errors.empty()) {
    result.median_error_px = result.max_error_px = std::numeric_limits<double>::quiet_NaN();
  } else {
    const size_t n = errors.size();
    result.median_error_px = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
    result.max_error_px = errors.back();
  }
  return result;
}

}  // namespace flsim
