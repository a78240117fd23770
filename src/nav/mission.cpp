#include "flsim/nav/mission.h"

#include <cmath>
#include <filesystem>

#include "flsim/scene/scene.h"
#include "flsim/util/error.h"
#include "flsim/util/yaml_reader.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

void requirePositive(double v, const std::string& where) {
  require(std::isfinite(v) && v > 0.0, where + ": must be a positive number, got " + formatNumber(v));
}

std::string prefix(const std::string& source) {
  return source.empty() ? std::string("mission") : source + ":";
}

MotionLimits parseLimits(YamlMap m) {
  MotionLimits l;
  l.max_speed_mps = m.number("max_speed_mps", l.max_speed_mps);
  l.max_turn_rate_rad_s = degToRad(m.number("max_turn_rate_deg_s", radToDeg(l.max_turn_rate_rad_s)));
  l.max_accel_mps2 = m.number("max_accel_mps2", l.max_accel_mps2);
  l.max_turn_accel_rad_s2 = degToRad(m.number("max_turn_accel_deg_s2", radToDeg(l.max_turn_accel_rad_s2)));
  m.finish();
  return l;
}

InsConfig parseIns(YamlMap m) {
  InsConfig c;
  c.velocity_noise_mps = m.number("velocity_noise_mps", c.velocity_noise_mps);
  c.velocity_bias_mps = m.number("velocity_bias_mps", c.velocity_bias_mps);
  c.velocity_bias_tau_s = m.number("velocity_bias_tau_s", c.velocity_bias_tau_s);
  c.heading_noise_rad = degToRad(m.number("heading_noise_deg", radToDeg(c.heading_noise_rad)));
  c.heading_bias_rad = degToRad(m.number("heading_bias_deg", radToDeg(c.heading_bias_rad)));
  c.heading_bias_tau_s = m.number("heading_bias_tau_s", c.heading_bias_tau_s);
  c.depth_noise_m = m.number("depth_noise_m", c.depth_noise_m);
  c.altitude_noise_m = m.number("altitude_noise_m", c.altitude_noise_m);
  m.finish();
  return c;
}

MissionLeg parseLeg(const YAML::Node& node, const std::string& where) {
  MissionLeg leg;
  leg.where = where;
  // `- return` may be written as a bare word.
  if (node.IsScalar()) {
    require(node.Scalar() == "return", where + ": expected inspect, goto or return, got '" + node.Scalar() + "'");
    leg.type = LegType::kReturn;
    return leg;
  }
  require(node.IsMap() && node.size() == 1, where + ": expected one of {inspect: {...}}, {goto: {x, y}} or return");
  const std::string kind = node.begin()->first.Scalar();
  const YAML::Node body = node.begin()->second;
  const std::string here = where + "." + kind;
  if (kind == "inspect") {
    leg.type = LegType::kInspect;
    YamlMap m(body, here);
    leg.asset = m.string("asset");
    require(!leg.asset.empty(), m.where("asset") + ": must not be empty");
    leg.standoff_m = m.number("standoff_m", leg.standoff_m);
    leg.corner_radius_m = m.number("corner_radius_m", leg.corner_radius_m);
    const long laps = m.integer("laps", leg.laps);
    require(laps >= 1 && laps <= 1000, m.where("laps") + ": must be in [1, 1000], got " + std::to_string(laps));
    leg.laps = static_cast<int>(laps);
    const std::string dir = m.string("direction", "ccw");
    if (dir == "ccw")
      leg.direction = LoopDirection::kCcw;
    else if (dir == "cw")
      leg.direction = LoopDirection::kCw;
    else
      throw Error(m.where("direction") + ": expected cw or ccw, got '" + dir + "'");
    m.finish();
  } else if (kind == "goto") {
    leg.type = LegType::kGoto;
    YamlMap m(body, here);
    leg.target_m = Vector2(m.number("x"), m.number("y"));
    m.finish();
  } else if (kind == "return") {
    leg.type = LegType::kReturn;
    require(body.IsNull() || (body.IsMap() && body.size() == 0), here + ": takes no parameters");
  } else {
    throw Error(where + ": unknown leg type '" + kind + "' (expected inspect, goto or return)");
  }
  return leg;
}

}  // namespace

// Bounds on what a mission describes: an AUV's motion, around a plant (far outside them, the
// trajectory's sampling runs out of memory or precision).
constexpr double kMaxCoordinateM = 1e5;

void MotionLimits::validate(const std::string& where) const {
  requirePositive(max_speed_mps, yamlWhere(where, "max_speed_mps"));
  requireInRange(max_speed_mps, 0.0, 20.0, yamlWhere(where, "max_speed_mps"));
  requireInRange(radToDeg(max_turn_rate_rad_s), 0.1, 360.0, yamlWhere(where, "max_turn_rate_deg_s"));
  requirePositive(max_accel_mps2, yamlWhere(where, "max_accel_mps2"));
  requireInRange(max_accel_mps2, 0.0, 10.0, yamlWhere(where, "max_accel_mps2"));
  requireInRange(radToDeg(max_turn_accel_rad_s2), 0.1, 3600.0, yamlWhere(where, "max_turn_accel_deg_s2"));
}

void Mission::validate() const {
  const std::string w = prefix(source);
  requireInRange(start.x, -kMaxCoordinateM, kMaxCoordinateM, yamlWhere(w, "start.x"));
  requireInRange(start.y, -kMaxCoordinateM, kMaxCoordinateM, yamlWhere(w, "start.y"));
  requireInRange(radToDeg(start.yaw), -360.0, 360.0, yamlWhere(w, "start.yaw_deg"));
  requirePositive(cruise_speed_mps, yamlWhere(w, "cruise_speed_mps"));
  requirePositive(ins_rate_hz, yamlWhere(w, "ins_rate_hz"));
  requirePositive(sonar_rate_hz, yamlWhere(w, "sonar_rate_hz"));
  requirePositive(altitude_m, yamlWhere(w, "altitude_m"));
  requireInRange(altitude_m, 0.0, 1000.0, yamlWhere(w, "altitude_m"));
  limits.validate(yamlWhere(w, "limits"));
  ins.validate(yamlWhere(w, "ins"));
  require(cruise_speed_mps <= limits.max_speed_mps,
          yamlWhere(w, "cruise_speed_mps") + ": " + formatNumber(cruise_speed_mps) + " exceeds limits.max_speed_mps " +
              formatNumber(limits.max_speed_mps));
  require(ins_rate_hz <= 1000.0, yamlWhere(w, "ins_rate_hz") + ": must be <= 1000, got " + formatNumber(ins_rate_hz));
  require(sonar_rate_hz <= ins_rate_hz, yamlWhere(w, "sonar_rate_hz") + ": " + formatNumber(sonar_rate_hz) +
                                            " exceeds ins_rate_hz " + formatNumber(ins_rate_hz));
  const double ratio = ins_rate_hz / sonar_rate_hz;
  require(std::abs(ratio - std::round(ratio)) < 1e-9 * ratio,
          yamlWhere(w, "sonar_rate_hz") + ": ins_rate_hz / sonar_rate_hz must be a whole number, got " +
              formatNumber(ins_rate_hz) + " / " + formatNumber(sonar_rate_hz));
  require(!legs.empty(), yamlWhere(w, "legs") + ": a mission needs at least one leg");
  for (const MissionLeg& leg : legs) {
    const std::string lw = leg.where.empty() ? yamlWhere(w, "legs") : leg.where;
    if (leg.type == LegType::kInspect) {
      require(!leg.asset.empty(), lw + ".inspect.asset: must not be empty");
      requirePositive(leg.standoff_m, lw + ".inspect.standoff_m");
      requireInRange(leg.standoff_m, 0.0, 1000.0, lw + ".inspect.standoff_m");
      require(leg.corner_radius_m >= 0.0 && leg.corner_radius_m <= leg.standoff_m,
              lw + ".inspect.corner_radius_m: must be in [0, standoff_m = " + formatNumber(leg.standoff_m) + "], got " +
                  formatNumber(leg.corner_radius_m));
      require(leg.laps >= 1, lw + ".inspect.laps: must be >= 1, got " + std::to_string(leg.laps));
    } else if (leg.type == LegType::kGoto) {
      requireInRange(leg.target_m.x(), -kMaxCoordinateM, kMaxCoordinateM, lw + ".goto.x");
      requireInRange(leg.target_m.y(), -kMaxCoordinateM, kMaxCoordinateM, lw + ".goto.y");
    }
  }
}

int Mission::insSamplesPerSonarFrame() const {
  return static_cast<int>(std::lround(ins_rate_hz / sonar_rate_hz));
}

void Mission::checkAgainst(const Scene& scene) const {
  require(scene.seabedZ() + altitude_m < 0.0, yamlWhere(prefix(source), "altitude_m") + ": " +
                                                  formatNumber(altitude_m) +
                                                  " m puts the vehicle above the sea surface (the seabed is " +
                                                  formatNumber(-scene.seabedZ()) + " m deep)");
  for (const MissionLeg& leg : legs) {
    if (leg.type != LegType::kInspect) continue;
    bool found = false;
    for (const AssetModel& a : scene.assets) found = found || a.spec.name == leg.asset;
    if (!found) {
      std::string names;
      for (const AssetModel& a : scene.assets) names += (names.empty() ? "" : ", ") + a.spec.name;
      const std::string scene_name = scene.description.source.empty() ? "the scene" : scene.description.source;
      throw Error((leg.where.empty() ? prefix(source) + " legs" : leg.where) + ".inspect.asset: no asset '" +
                  leg.asset + "' in " + scene_name + " (assets: " + (names.empty() ? "none" : names) + ")");
    }
  }
}

Mission parseMission(const YAML::Node& root, const std::string& where, const std::string& base_dir) {
  Mission mission;
  YamlMap top(root, where);
  const std::string scene = top.string("scene");
  require(!scene.empty(), top.where("scene") + ": must not be empty");
  mission.scene_path = fs::path(scene).is_absolute() ? scene : (fs::path(base_dir) / scene).lexically_normal().string();
  {
    YamlMap s(top.child("start"), top.where("start"));
    mission.start.x = s.number("x");
    mission.start.y = s.number("y");
    mission.start.yaw = degToRad(s.number("yaw_deg", 0.0));
    s.finish();
  }
  mission.cruise_speed_mps = top.number("cruise_speed_mps", mission.cruise_speed_mps);
  mission.ins_rate_hz = top.number("ins_rate_hz", mission.ins_rate_hz);
  mission.sonar_rate_hz = top.number("sonar_rate_hz", mission.sonar_rate_hz);
  mission.altitude_m = top.number("altitude_m", mission.altitude_m);
  if (top.has("limits")) mission.limits = parseLimits(YamlMap(top.child("limits"), top.where("limits")));
  if (top.has("ins")) mission.ins = parseIns(YamlMap(top.child("ins"), top.where("ins")));
  if (!top.has("legs")) throw Error(top.where("legs") + ": required key is missing");
  const YAML::Node legs = top.child("legs");
  require(legs.IsSequence(), top.where("legs") + ": expected a list of legs");
  for (size_t i = 0; i < legs.size(); ++i)
    mission.legs.push_back(parseLeg(legs[i], top.where("legs") + "[" + std::to_string(i) + "]"));
  top.finish();
  return mission;
}

Mission loadMission(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  const std::string base = fs::path(path).parent_path().string();
  Mission mission = parseMission(root, path + ":", base.empty() ? "." : base);
  mission.source = path;
  mission.validate();
  return mission;
}

}  // namespace flsim
