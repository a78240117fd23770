#pragma once
// How one closed-loop run is configured: the paper's two experiments (localization from a wide
// disc, tracking from a known pose), the observation models used, the particle count, the seed,
// and the filter and perception parameters. Plain struct with defaults; validate() names the
// field. A run config YAML (parseRunConfig) sets the same fields; CLI flags override it.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>

#include "flsim/perception/simulated_perception.h"
#include "flsim/pf/pf_params.h"

namespace flsim {

/// The paper's experiments (Sec. IV).
enum class RunMode {
  kLocalization,  // particles uniform in a disc of init_radius_m (100 m) around the start, yaw uniform
  kTracking,      // particles in a disc of init_radius_m (1 m), yaw perturbed by U(-pi/20, pi/20)
};
/// Which observation models weigh the particles: PF-SAD or PF-(SAD+PRec).
enum class ObservationSet { kSad, kSadPrec };

const char* runModeName(RunMode m);                // "localization", "tracking"
const char* observationSetName(ObservationSet o);  // "sad", "sad+prec"
/// Parses the names above; throws Error naming `what` and the value.
RunMode parseRunMode(const std::string& text, const std::string& what);
ObservationSet parseObservationSet(const std::string& text, const std::string& what);

struct MissionOptions {
  RunMode mode{RunMode::kTracking};
  ObservationSet observations{ObservationSet::kSadPrec};
  size_t particles{0};                           // 0 = the paper's: 3000 for localization, 1500 for tracking
  uint64_t seed{1};                              // INS errors use it as is (same as `flsim trajectory --seed`);
                                                 // filter, detector, recogniser and speckle use hashes of it
  double init_radius_m{-1.0};                    // [m] < 0 = the paper's: 100 (localization), 1 (tracking)
  double tracking_yaw_half_width_rad{kPi / 20};  // [rad] tracking init yaw perturbation
  PfParams pf;
  bool recovery_around_start{true};  // recovery disc centred on the start (pf.recovery.centre_m unused)
  SimulatedDetectorParams detector;
  SimulatedPlaceParams place;
  // Convergence: the error stays below both bounds from some frame to the end of the mission.
  double converged_error_m{1.0};             // [m] > 0
  double converged_yaw_rad{degToRad(10.0)};  // [rad] > 0
  int particle_snapshots{6};                 // particle clouds kept for the map plot, >= 0
  size_t snapshot_max_particles{800};        // particles kept per snapshot (evenly strided), >= 1
  // Frames in which no asset can appear (all farther than R_max + their radius from the sonar)
  // are not rendered: simulated perception then sees an empty instance map, exactly what the
  // render would give it. Set this when perception looks at the image itself (a network).
  bool render_all_frames{false};

  /// The particle count and disc radius after applying the paper's defaults.
  size_t effectiveParticles() const;
  double effectiveInitRadius() const;
  /// Throws Error("<where>.<field>: ...") for the first impossible value.
  void validate(const std::string& where = "run") const;
};

/// Reads a run config file. Keys (all optional, strict): mode, observations, particles, seed,
/// init {radius_m, yaw_half_width_deg}, convergence {error_m, yaw_deg}, snapshots {count,
/// max_particles}, render_all_frames, pf {see parsePfParams}, detector {see
/// parseSimulatedDetectorParams}, place_recognizer {see parseSimulatedPlaceParams}.
MissionOptions loadRunConfig(const std::string& path);
/// The same from a parsed node (`where` prefixes errors).
MissionOptions parseRunConfig(const YAML::Node& root, const std::string& where);

}  // namespace flsim
