#include "flsim/pf/pf_params_yaml.h"

#include "flsim/util/error.h"
#include "flsim/util/yaml_reader.h"

namespace flsim {
namespace {

int intKey(YamlMap& m, const std::string& key, int fallback) {
  const long v = m.integer(key, fallback);
  require(v <= 100'000'000, m.where(key) + ": too large: " + std::to_string(v));
  return int(v);
}

double degKey(YamlMap& m, const std::string& key, double fallback_rad) {
  return degToRad(m.number(key, radToDeg(fallback_rad)));
}

}  // namespace

PfParams parsePfParams(const YAML::Node& node, const std::string& where, bool* recovery_centre_given) {
  PfParams p;
  YamlMap m(node, where);
  if (recovery_centre_given) *recovery_centre_given = false;
  if (m.has("motion")) {
    YamlMap s(m.child("motion"), m.where("motion"));
    MotionNoise& n = p.motion;
    n.alpha1 = s.number("alpha1", n.alpha1);
    n.alpha2 = s.number("alpha2", n.alpha2);
    n.alpha3 = s.number("alpha3", n.alpha3);
    n.alpha4 = s.number("alpha4", n.alpha4);
    n.min_translation_std_m = s.number("min_translation_std_m", n.min_translation_std_m);
    n.min_rotation_std_rad = degKey(s, "min_rotation_std_deg", n.min_rotation_std_rad);
    s.finish();
  }
  if (m.has("sad")) {
    YamlMap s(m.child("sad"), m.where("sad"));
    p.sad.eta = s.number("eta", p.sad.eta);
    p.sad.outlier_distance = s.number("outlier_distance", p.sad.outlier_distance);
    s.finish();
  }
  if (m.has("prec")) {
    YamlMap s(m.child("prec"), m.where("prec"));
    p.prec.alpha = s.number("alpha", p.prec.alpha);
    s.finish();
  }
  if (m.has("resample")) {
    YamlMap s(m.child("resample"), m.where("resample"));
    p.resample.ess_threshold = s.number("ess_threshold", p.resample.ess_threshold);
    p.resample.roughen_xy_m = s.number("roughen_xy_m", p.resample.roughen_xy_m);
    p.resample.roughen_yaw_rad = degKey(s, "roughen_yaw_deg", p.resample.roughen_yaw_rad);
    s.finish();
  }
  if (m.has("recovery")) {
    YamlMap s(m.child("recovery"), m.where("recovery"));
    RecoveryParams& r = p.recovery;
    r.enabled = s.boolean("enabled", r.enabled);
    r.alpha_slow = s.number("alpha_slow", r.alpha_slow);
    r.alpha_fast = s.number("alpha_fast", r.alpha_fast);
    if (s.has("centre_m")) {
      const std::vector<double> c = s.numbers("centre_m", 2);
      r.centre_m = Vector2(c[0], c[1]);
      if (recovery_centre_given) *recovery_centre_given = true;
    }
    r.radius_m = s.number("radius_m", r.radius_m);
    s.finish();
    r.validate(m.where("recovery"));  // also when disabled: a typo'd value should not wait
  }
  if (m.has("orbit")) {
    YamlMap s(m.child("orbit"), m.where("orbit"));
    p.orbit.fraction = s.number("fraction", p.orbit.fraction);
    s.finish();
  }
  if (m.has("sensor_reset")) {
    YamlMap s(m.child("sensor_reset"), m.where("sensor_reset"));
    SensorResetParams& r = p.sensor_reset;
    r.enabled = s.boolean("enabled", r.enabled);
    r.likelihood_threshold = s.number("likelihood_threshold", r.likelihood_threshold);
    r.smoothing = s.number("smoothing", r.smoothing);
    r.max_fraction = s.number("max_fraction", r.max_fraction);
    r.center_std_px = s.number("center_std_px", r.center_std_px);
    r.angle_std_rad = degKey(s, "angle_std_deg", r.angle_std_rad);
    s.finish();
    r.validate(m.where("sensor_reset"));
  }
  if (m.has("kld")) {
    YamlMap s(m.child("kld"), m.where("kld"));
    KldParams& k = p.kld;
    k.enabled = s.boolean("enabled", k.enabled);
    k.bin_xy_m = s.number("bin_xy_m", k.bin_xy_m);
    k.bin_yaw_rad = degKey(s, "bin_yaw_deg", k.bin_yaw_rad);
    k.error = s.number("error", k.error);
    k.z = s.number("z", k.z);
    k.min_particles = intKey(s, "min_particles", k.min_particles);
    k.max_particles = intKey(s, "max_particles", k.max_particles);
    s.finish();
    k.validate(m.where("kld"));
  }
  if (m.has("estimate")) {
    YamlMap s(m.child("estimate"), m.where("estimate"));
    EstimateParams& e = p.estimate;
    e.cell_xy_m = s.number("cell_xy_m", e.cell_xy_m);
    e.cell_yaw_rad = degKey(s, "cell_yaw_deg", e.cell_yaw_rad);
    e.max_modes = intKey(s, "max_modes", e.max_modes);
    s.finish();
  }
  m.finish();
  p.validate(where);
  return p;
}

}  // namespace flsim
