#include "flsim/sonar/frame_io.h"

#include "flsim/util/error.h"
#include "flsim/util/npy.h"

namespace flsim {

nlohmann::json poseJson(const Isometry3& X) {
  const Pose3 p = Pose3::fromIsometry(X);
  nlohmann::json m = nlohmann::json::array();
  const Eigen::Matrix4d M = X.matrix();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(M(r, c));
    m.push_back(row);
  }
  return {{"x", p.x}, {"y", p.y}, {"z", p.z}, {"roll", p.roll}, {"pitch", p.pitch}, {"yaw", p.yaw}, {"matrix", m}};
}

nlohmann::json sonarConfigJson(const SonarConfig& c) {
  const SonarImaging& g = c.imaging;
  const char* speckle = g.speckle == SpeckleModel::kOff           ? "off"
                        : g.speckle == SpeckleModel::kExponential ? "exponential"
                                                                  : "rayleigh";
  nlohmann::json j = {{"max_range_m", c.max_range_m},
                      {"min_range_m", c.min_range_m},
                      {"horizontal_fov_deg", radToDeg(c.horizontal_fov_rad)},
                      {"vertical_aperture_deg", radToDeg(c.vertical_aperture_rad)},
                      {"num_beams", c.num_beams},
                      {"elevation_rays", c.elevation_rays},
                      {"subbeam_rays", c.subbeam_rays},
                      {"bearing_spacing", c.bearing_spacing == BearingSpacing::kUniform ? "uniform" : "sine"},
                      {"range_resolution_m", c.range_resolution_m},
                      {"frequency_hz", c.frequency_hz},
                      {"mount",
                       {{"x_m", c.mount_offset_m.x()},
                        {"y_m", c.mount_offset_m.y()},
                        {"z_m", c.mount_offset_m.z()},
                        {"tilt_deg", radToDeg(c.mount_tilt_rad)},
                        {"yaw_deg", radToDeg(c.mount_yaw_rad)},
                        {"roll_deg", radToDeg(c.mount_roll_rad)}}},
                      {"image", {{"width_px", c.image_width_px}, {"height_px", c.image_height_px}}},
                      {"imaging",
                       {{"incidence", g.incidence},
                        {"elevation_pattern", g.elevation_pattern},
                        {"spreading_loss", g.spreading_loss},
                        {"tvg", g.tvg},
                        {"tvg_spreading_exponent", g.tvg_spreading_exponent},
                        {"footprint_spreading", g.footprint_spreading},
                        {"max_footprint_m", g.max_footprint_m},
                        {"max_asset_footprint_m", g.max_asset_footprint_m},
                        {"azimuth_leakage", g.azimuth_leakage},
                        {"azimuth_beamwidth_deg", radToDeg(g.azimuth_beamwidth_rad)},
                        {"sidelobe_db", g.sidelobe_db},
                        {"sidelobe_beams", g.sidelobe_beams},
                        {"speckle", speckle},
                        {"speckle_mode", g.speckle_mode == SpeckleMode::kScatterer ? "scatterer" : "frame"},
                        {"speckle_cell_m", g.speckle_cell_m},
                        {"noise", g.noise},
                        {"noise_db", g.noise_db},
                        {"gain_db", g.gain_db},
                        {"dynamic_range_db", g.dynamic_range_db},
                        {"gamma", g.gamma}}}};
  if (!c.bearings_rad.empty()) {
    nlohmann::json b = nlohmann::json::array();
    for (double x : c.bearings_rad) b.push_back(radToDeg(x));
    j["bearings_deg"] = b;
  }
  return j;
}

nlohmann::json obbJson(const Obb& o) {
  nlohmann::json corners = nlohmann::json::array();
  for (const auto& c : o.corners) corners.push_back({c.x(), c.y()});
  return {{"center", {o.center.x(), o.center.y()}},
          {"angle", o.angle},
          {"size", {o.size.x(), o.size.y()}},
          {"corners", corners}};
}

cv::Mat fanImage(const SonarFrame& f) {
  return cv::Mat(f.height, f.width, CV_8UC1, const_cast<uint8_t*>(f.fan.data())).clone();
}

cv::Mat fanInstanceImage(const SonarFrame& f) {
  return cv::Mat(f.height, f.width, CV_16UC1, const_cast<uint16_t*>(f.fan_instance.data())).clone();
}

template <typename T>
static cv::Mat polarDisplay(const AlignedVector<T>& src, const SonarFrame& f, int type) {
  cv::Mat m(f.bins, f.beams, type);
  for (int k = 0; k < f.bins; ++k)
    for (int b = 0; b < f.beams; ++b) m.at<T>(f.bins - 1 - k, f.beams - 1 - b) = src[f.polarIndex(b, k)];
  return m;
}

cv::Mat polarImage(const SonarFrame& f) {
  return polarDisplay(f.polar_u8, f, CV_8UC1);
}

long countInstancePixels(const SonarFrame& f, uint16_t id) {
  long n = 0;
  for (uint16_t v : f.fan_instance) n += v == id;
  return n;
}

void writeFrameFiles(const SonarFrame& f, StagedOutput& out, const PngOptions& png) {
  if (!f.ranges_formed || !f.rangeMapsSized())
    throw Error("frame files: the frame was rendered without its range maps (SonarFrame::with_ranges)");
  writePng(out.path("fan.png"), fanImage(f), png);
  writePng(out.path("polar.png"), polarImage(f), png);
  writePng(out.path("fan_instances.png"), fanInstanceImage(f), png);
  writePng(out.path("polar_instances.png"), polarDisplay(f.polar_instance, f, CV_16UC1), png);
  const auto B = size_t(f.beams), K = size_t(f.bins);
  writeNpy(out.path("polar_intensity.npy"), f.polar.data(), B, K);
  writeNpy(out.path("polar_range.npy"), f.polar_range.data(), B, K);
  writeNpy(out.path("polar_instances.npy"), f.polar_instance.data(), B, K);
  writeNpy(out.path("fan_range.npy"), f.fan_range.data(), size_t(f.height), size_t(f.width));
}

nlohmann::json frameJson(const Scene& scene, const SonarRenderer& renderer, const SonarFrame& f, const Isometry3& X_MB,
                         const Isometry3& X_MS, uint64_t seed) {
  nlohmann::json assets = nlohmann::json::array();
  for (size_t j = 0; j < scene.assets.size(); ++j) {
    const AssetModel& a = scene.assets[j];
    const Obb obb = projectObb(X_MS, a.pose(), a.footprint_m, renderer.projection());
    assets.push_back({{"name", a.spec.name},
                      {"class", a.spec.class_name},
                      {"instance_id", assetInstance(j)},
                      {"visible_pixels", countInstancePixels(f, assetInstance(j))},
                      {"in_view", obb.in_view},
                      {"obb_pose", obbJson(obb)}});
  }
  nlohmann::json bearings = nlohmann::json::array();
  for (double b : renderer.bearings()) bearings.push_back(b);
  return {{"vehicle_pose", poseJson(X_MB)},
          {"sonar_pose", poseJson(X_MS)},
          {"seed", seed},
          {"sonar_config", sonarConfigJson(renderer.config())},
          {"range_bins", renderer.config().numRangeBins()},
          {"absorption_db_per_m", renderer.absorptionDbPerM()},
          {"sound_speed_mps", scene.description.water.sound_speed_mps},
          {"bearings_rad", bearings},
          {"polar_layout",
           "npy arrays are [beam][bin], beams in ascending bearing (starboard first), bin k centred "
           "on (k + 0.5) * range_resolution_m, a two-way travel time of 2 (k + 0.5) range_resolution_m / "
           "sound_speed_mps; polar.png shows far range at the top and port on the left"},
          {"instance_ids", "0 no echo, 1 seabed, 2 + j asset j (scene order)"},
          {"assets", assets}};
}

}  // namespace flsim
