#include "flsim/mission/mission_options.h"

#include <cmath>

#include "flsim/perception/perception_yaml.h"
#include "flsim/pf/pf_params_yaml.h"
#include "flsim/util/error.h"
#include "flsim/util/yaml_reader.h"

namespace flsim {

const char* runModeName(RunMode m) {
  return m == RunMode::kLocalization ? "localization" : "tracking";
}
const char* observationSetName(ObservationSet o) {
  return o == ObservationSet::kSad ? "sad" : "sad+prec";
}

RunMode parseRunMode(const std::string& text, const std::string& what) {
  if (text == "localization") return RunMode::kLocalization;
  if (text == "tracking") return RunMode::kTracking;
  throw Error(what + ": must be localization or tracking, got \"" + text + "\"");
}

ObservationSet parseObservationSet(const std::string& text, const std::string& what) {
  if (text == "sad") return ObservationSet::kSad;
  if (text == "sad+prec") return ObservationSet::kSadPrec;
  throw Error(what + ": must be sad or sad+prec, got \"" + text + "\"");
}

size_t MissionOptions::effectiveParticles() const {
  if (particles > 0) return particles;
  return mode == RunMode::kLocalization ? 3000 : 1500;
}

double MissionOptions::effectiveInitRadius() const {
  if (init_radius_m >= 0.0) return init_radius_m;
  return mode == RunMode::kLocalization ? 100.0 : 1.0;
}

void MissionOptions::validate(const std::string& where) const {
  require(particles <= 10'000'000, where + ".particles: at most 10000000, got " + std::to_string(particles));
  require(init_radius_m < 0.0 || init_radius_m <= 1e5,  // (< 0: the mode's default)
          where + ".init.radius_m: must be in [0, 100000], got " + formatNumber(init_radius_m));
  require(std::isfinite(tracking_yaw_half_width_rad) && tracking_yaw_half_width_rad >= 0.0 &&
              tracking_yaw_half_width_rad <= kPi,
          where + ".init.yaw_half_width_deg: must be in [0, 180], got " +
              formatNumber(radToDeg(tracking_yaw_half_width_rad)));
  require(std::isfinite(converged_error_m) && converged_error_m > 0.0,
          where + ".converged_error_m: must be > 0, got " + formatNumber(converged_error_m));
  require(std::isfinite(converged_yaw_rad) && converged_yaw_rad > 0.0,
          where + ".convergence.yaw_deg: must be > 0, got " + formatNumber(radToDeg(converged_yaw_rad)));
  require(particle_snapshots >= 0 && particle_snapshots <= 100,
          where + ".particle_snapshots: must be in [0, 100], got " + std::to_string(particle_snapshots));
  require(snapshot_max_particles >= 1, where + ".snapshot_max_particles: must be >= 1");
  pf.validate(where + ".pf");
  detector.validate(where + ".detector");
  place.validate(where + ".place_recognizer");
}

MissionOptions parseRunConfig(const YAML::Node& root, const std::string& where) {
  MissionOptions o;
  YamlMap m(root, where);
  if (m.has("mode")) o.mode = parseRunMode(m.string("mode"), m.where("mode"));
  if (m.has("observations")) o.observations = parseObservationSet(m.string("observations"), m.where("observations"));
  if (m.has("particles")) {  // (left out: the mode's default; 0 is not a particle count)
    const long particles = m.integer("particles", 0);
    require(particles >= 1 && particles <= 10'000'000,
            m.where("particles") + ": must be in [1, 10000000], got " + std::to_string(particles));
    o.particles = size_t(particles);
  }
  if (m.has("seed")) o.seed = uint64_t(m.integer("seed", 1));
  if (m.has("init")) {
    YamlMap s(m.child("init"), m.where("init"));
    if (s.has("radius_m")) {
      o.init_radius_m = s.number("radius_m");
      require(o.init_radius_m >= 0.0, s.where("radius_m") + ": must be >= 0, got " + formatNumber(o.init_radius_m));
    }
    o.tracking_yaw_half_width_rad = degToRad(s.number("yaw_half_width_deg", radToDeg(o.tracking_yaw_half_width_rad)));
    require(o.tracking_yaw_half_width_rad >= 0.0 && o.tracking_yaw_half_width_rad <= kPi,
            s.where("yaw_half_width_deg") + ": must be in [0, 180]");
    s.finish();
  }
  if (m.has("convergence")) {
    YamlMap s(m.child("convergence"), m.where("convergence"));
    o.converged_error_m = s.number("error_m", o.converged_error_m);
    require(o.converged_error_m > 0.0, s.where("error_m") + ": must be > 0, got " + formatNumber(o.converged_error_m));
    o.converged_yaw_rad = degToRad(s.number("yaw_deg", radToDeg(o.converged_yaw_rad)));
    require(o.converged_yaw_rad > 0.0, s.where("yaw_deg") + ": must be > 0");
    s.finish();
  }
  if (m.has("snapshots")) {
    YamlMap s(m.child("snapshots"), m.where("snapshots"));
    o.particle_snapshots = int(std::min<long>(s.integer("count", o.particle_snapshots), 1000));
    require(o.particle_snapshots <= 100, s.where("count") + ": at most 100");
    const long max_particles = s.integer("max_particles", long(o.snapshot_max_particles));
    require(max_particles >= 1, s.where("max_particles") + ": must be >= 1, got " + std::to_string(max_particles));
    o.snapshot_max_particles = size_t(max_particles);
    s.finish();
  }
  o.render_all_frames = m.boolean("render_all_frames", o.render_all_frames);
  if (m.has("pf")) {
    bool centre_given = false;
    o.pf = parsePfParams(m.child("pf"), m.where("pf"), &centre_given);
    o.recovery_around_start = !centre_given;
  }
  if (m.has("detector")) o.detector = parseSimulatedDetectorParams(m.child("detector"), m.where("detector"));
  if (m.has("place_recognizer"))
    o.place = parseSimulatedPlaceParams(m.child("place_recognizer"), m.where("place_recognizer"));
  m.finish();
  o.validate(where.empty() || where.back() != ':' ? where : where + " run");
  return o;
}

MissionOptions loadRunConfig(const std::string& path) {
  return parseRunConfig(loadYamlFile(path), path + ":");
}

}  // namespace flsim
