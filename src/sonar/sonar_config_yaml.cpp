#include "flsim/sonar/sonar_config_yaml.h"

#include "flsim/util/error.h"
#include "flsim/util/yaml_reader.h"

namespace flsim {
namespace {

int intKey(YamlMap& m, const std::string& key, int fallback) {
  const long v = m.integer(key, fallback);
  if (v > 1'000'000'000) throw Error(m.where(key) + ": too large");
  return static_cast<int>(v);
}

double degKey(YamlMap& m, const std::string& key, double fallback_rad) {
  return degToRad(m.number(key, radToDeg(fallback_rad)));
}

}  // namespace

SonarConfig parseSonarConfig(const YAML::Node& node, const std::string& where) {
  SonarConfig c;
  YamlMap m(node, where);
  c.max_range_m = m.number("max_range_m", c.max_range_m);
  c.min_range_m = m.number("min_range_m", c.min_range_m);
  c.horizontal_fov_rad = degKey(m, "horizontal_fov_deg", c.horizontal_fov_rad);
  c.vertical_aperture_rad = degKey(m, "vertical_aperture_deg", c.vertical_aperture_rad);
  c.num_beams = intKey(m, "num_beams", c.num_beams);
  c.elevation_rays = intKey(m, "elevation_rays", c.elevation_rays);
  c.subbeam_rays = intKey(m, "subbeam_rays", c.subbeam_rays);
  c.bearing_spacing =
      m.choice("bearing_spacing", {"uniform", "sine"}) == 0 ? BearingSpacing::kUniform : BearingSpacing::kSine;
  if (m.has("bearings_deg"))
    for (double b : m.numbers("bearings_deg")) c.bearings_rad.push_back(degToRad(b));
  // The default bin size follows max_range_m unless given (512 bins, one per image row).
  c.range_resolution_m = m.number("range_resolution_m", c.max_range_m / 512.0);
  c.frequency_hz = m.number("frequency_hz", c.frequency_hz);
  if (m.has("mount")) {
    YamlMap mm(m.child("mount"), m.where("mount"));
    c.mount_offset_m.x() = mm.number("x_m", c.mount_offset_m.x());
    c.mount_offset_m.y() = mm.number("y_m", c.mount_offset_m.y());
    c.mount_offset_m.z() = mm.number("z_m", c.mount_offset_m.z());
    c.mount_tilt_rad = degKey(mm, "tilt_deg", c.mount_tilt_rad);
    c.mount_yaw_rad = degKey(mm, "yaw_deg", c.mount_yaw_rad);
    c.mount_roll_rad = degKey(mm, "roll_deg", c.mount_roll_rad);
    mm.finish();
  }
  if (m.has("image")) {
    YamlMap im(m.child("image"), m.where("image"));
    c.image_width_px = intKey(im, "width_px", c.image_width_px);
    c.image_height_px = intKey(im, "height_px", c.image_height_px);
    im.finish();
  }
  if (m.has("imaging")) {
    SonarImaging& g = c.imaging;
    YamlMap im(m.child("imaging"), m.where("imaging"));
    g.incidence = im.boolean("incidence", g.incidence);
    g.elevation_pattern = im.boolean("elevation_pattern", g.elevation_pattern);
    g.spreading_loss = im.boolean("spreading_loss", g.spreading_loss);
    g.tvg = im.boolean("tvg", g.tvg);
    g.tvg_spreading_exponent = im.number("tvg_spreading_exponent", g.tvg_spreading_exponent);
    g.footprint_spreading = im.boolean("footprint_spreading", g.footprint_spreading);
    g.max_footprint_m = im.number("max_footprint_m", g.max_footprint_m);
    g.max_asset_footprint_m = im.number("max_asset_footprint_m", g.max_asset_footprint_m);
    g.azimuth_leakage = im.boolean("azimuth_leakage", g.azimuth_leakage);
    g.azimuth_beamwidth_rad = degKey(im, "azimuth_beamwidth_deg", g.azimuth_beamwidth_rad);
    g.sidelobe_db = im.number("sidelobe_db", g.sidelobe_db);
    g.sidelobe_beams = intKey(im, "sidelobe_beams", g.sidelobe_beams);
    static constexpr SpeckleModel kModels[] = {SpeckleModel::kExponential, SpeckleModel::kRayleigh, SpeckleModel::kOff};
    g.speckle = kModels[im.choice("speckle", {"exponential", "rayleigh", "off"})];
    g.speckle_mode =
        im.choice("speckle_mode", {"scatterer", "frame"}) == 0 ? SpeckleMode::kScatterer : SpeckleMode::kFrame;
    g.speckle_cell_m = im.number("speckle_cell_m", g.speckle_cell_m);
    g.noise = im.boolean("noise", g.noise);
    g.noise_db = im.number("noise_db", g.noise_db);
    g.gain_db = im.number("gain_db", g.gain_db);
    g.dynamic_range_db = im.number("dynamic_range_db", g.dynamic_range_db);
    g.gamma = im.number("gamma", g.gamma);
    im.finish();
  }
  m.finish();
  c.validate(where);
  return c;
}

SonarConfig loadSonarConfig(const std::string& path) {
  return parseSonarConfig(loadYamlFile(path), path + ": sonar");
}

}  // namespace flsim
