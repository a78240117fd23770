#pragma once
// A mission plan: where the vehicle starts, how fast it may move, how often its sensors sample,
// and the legs it flies (inspect an asset, go to a point, return to the start). Read from YAML
// in exactly one place (parseMission); immutable afterwards. The trajectory generator turns it
// into ground truth (trajectory.h), the INS model into measurements (ins_model.h).
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "flsim/geometry/pose.h"
#include "flsim/nav/ins_model.h"

namespace flsim {

struct Scene;

/// Kinematic limits of the vehicle (a hover-capable inspection AUV). The generator never
/// exceeds them; validate() rejects impossible values instead of clamping.
struct MotionLimits {
  double max_speed_mps{1.0};                    // [m/s] horizontal speed, > 0
  double max_turn_rate_rad_s{degToRad(10.0)};   // [rad/s] |yaw rate|, > 0
  double max_accel_mps2{0.1};                   // [m/s^2] |horizontal acceleration|, > 0
  double max_turn_accel_rad_s2{degToRad(5.0)};  // [rad/s^2] |yaw acceleration|, > 0

  /// Throws Error("<where>.<field>: ...") for the first non-positive or non-finite value.
  void validate(const std::string& where) const;
};

enum class LegType { kInspect, kGoto, kReturn };
/// Sense of an inspection loop seen from above (map z up): kCcw = counter-clockwise.
enum class LoopDirection { kCcw, kCw };

/// One leg of a mission. Fields not used by the leg's type keep their defaults.
struct MissionLeg {
  LegType type{LegType::kGoto};
  std::string where;  // "mission1.yaml: legs[2]" for error messages
  // inspect: a near-rectangular loop whose sides lie standoff_m from the asset's footprint,
  // corners rounded with corner_radius_m, yaw always pointing at the asset origin.
  std::string asset;            // asset name in the scene
  double standoff_m{8.0};       // [m] side distance from the footprint, > 0
  double corner_radius_m{0.0};  // [m] in (0, standoff_m]; 0 = standoff_m / 2
  int laps{1};                  // full loops, >= 1
  LoopDirection direction{LoopDirection::kCcw};
  // goto: straight line to target_m, yaw along the direction of travel.
  Vector2 target_m{0.0, 0.0};  // [m] map x, y
};

/// A mission. Times are mission time [s] from 0; the vehicle starts at rest at `start`.
struct Mission {
  std::string source;            // the mission file (for messages); empty when built in code
  std::string scene_path;        // scene file, resolved against the mission file's folder
  Pose2 start;                   // start pose in M [m, rad]
  double cruise_speed_mps{0.5};  // [m/s] speed along legs, in (0, limits.max_speed_mps]
  double ins_rate_hz{20.0};      // [Hz] trajectory and INS sample rate, > 0
  double sonar_rate_hz{5.0};     // [Hz] sonar frame rate; ins_rate_hz / sonar_rate_hz is a whole number
  double altitude_m{3.0};        // [m] height above the seabed plane, > 0
  MotionLimits limits;
  InsConfig ins;
  std::vector<MissionLeg> legs;  // at least one

  /// Throws Error naming the field (and the file when `source` is set) for the first
  /// impossible value: non-positive rates or speeds, cruise above the speed limit, a sonar
  /// rate that does not divide the INS rate, an inspect leg with standoff <= 0, a corner radius
  /// outside [0, standoff] or laps < 1.
  void validate() const;
  /// INS samples between two sonar frames (ins_rate_hz / sonar_rate_hz, >= 1).
  int insSamplesPerSonarFrame() const;
  /// Throws Error naming the leg when an inspect leg names an asset the scene lacks.
  void checkAgainst(const Scene& scene) const;
};

/// Parses a mission. Keys (strict; unknown keys are errors):
///   scene (path), start {x, y, yaw_deg}, cruise_speed_mps, ins_rate_hz, sonar_rate_hz,
///   altitude_m, limits {max_speed_mps, max_turn_rate_deg_s, max_accel_mps2,
///   max_turn_accel_deg_s2} (optional), ins {see InsConfig} (optional), legs: a list whose
///   items are {inspect: {asset, standoff_m, corner_radius_m, laps, direction: cw|ccw}}, {goto: {x, y}} or
///   `return`. `where` prefixes errors ("mission1.yaml:"), `base_dir` resolves `scene`.
Mission parseMission(const YAML::Node& root, const std::string& where, const std::string& base_dir);

/// Reads and validates a mission file; throws Error naming the file, key and value. Does not
/// load the scene (the caller does, with loadScene(mission.scene_path)).
Mission loadMission(const std::string& path);

}  // namespace flsim
