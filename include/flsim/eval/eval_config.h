#pragma once
// What `flsim eval` runs and how it scores it: the paper's protocol (Sec. IV: localization and
// tracking, PF-SAD and PF-(SAD+PRec), missions 1-3, M runs per cell) and the definitions the
// paper leaves out (metric sampling, success, convergence, accuracy), plus the sweep over
// perception quality and particle count. Plain structs with defaults; validate() names the
// field; loadEvalConfig reads the YAML (strict), CLI flags override it.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "flsim/mission/mission_options.h"

namespace flsim {

/// A row of the tables: the paper's two methods (its Table I rows, with the paper's filter as
/// flsim implements it) and the same observation sets with flsim's filter additions, sensor
/// resetting from the detections and the SAD outlier cap (docs/pf.md), which the paper does not
/// have. The values of the first two equal ObservationSet's.
enum class EvalMethod { kSad = 0, kSadPrec = 1, kSadSr = 2, kSadPrecSr = 3 };
/// "PF-SAD", "PF-SAD+PRec", "PF-SAD+SR", "PF-SAD+PRec+SR".
const char* evalMethodName(EvalMethod method);
/// The observation models a method uses.
ObservationSet methodObservations(EvalMethod method);
/// True for the methods with flsim's sensor resetting and outlier cap.
bool methodResets(EvalMethod method);
/// The paper's method with the same observations (itself for kSad, kSadPrec).
EvalMethod paperMethod(EvalMethod method);
/// The SAD outlier cap a resetting method uses when the run config does not set one.
constexpr double kEvalOutlierDistance = 3.0;
/// Accepts "PF-SAD", "sad", "PF-SAD+PRec", "PF-(SAD+PRec)", "sad+prec", and the same with
/// "+SR" (case-insensitive); throws Error naming `what` and the value otherwise.
EvalMethod parseEvalMethod(const std::string& text, const std::string& what);

/// The scores of one run, computed from its per-frame records (eval_metrics.h).
struct EvalDefinitions {
  double sample_spacing_m{1.0};  // [m] > 0: metrics are sampled every time the vehicle has travelled this far
  double success_error_m{1.0};   // [m] > 0: position error bound from convergence to the end
  double success_yaw_rad{0.1};   // [rad] > 0: |yaw error| bound from convergence to the end

  void validate(const std::string& where) const;
};

/// The sweep parameters (`--sweep`), in the order of the report.
enum class SweepParameter {
  kDetectorNoise,  // scale factor on the detector's centre and angle noise (1 = defaults)
  kMissProbability,
  kWrongRegionProbability,  // PRec confusion: another region of the same asset
  kParticles,
};
constexpr int kNumSweepParameters = 4;
const char* sweepParameterName(SweepParameter p);   // "detector_noise_scale", ...
const char* sweepParameterLabel(SweepParameter p);  // axis label with unit

/// Success rate against one perception or filter parameter at a time, all others at the base
/// run options. Fewer runs per point than the main table so the sweep stays a few minutes.
struct SweepConfig {
  bool enabled{false};
  RunMode mode{RunMode::kLocalization};  // the hard case: what breaks first
  size_t runs{5};                        // runs per (point, method, mission), >= 1
  // Methods swept: flsim's filter by default, the one whose breaking points are news (the
  // paper's filter already fails at the default perception, see the main table).
  std::vector<EvalMethod> methods{EvalMethod::kSadSr, EvalMethod::kSadPrecSr};
  std::vector<double> detector_noise_scale{0.0, 1.0, 2.0, 4.0};
  std::vector<double> miss_probability{0.0, 0.1, 0.3, 0.6};
  std::vector<double> wrong_region_probability{0.0, 0.05, 0.2, 0.5};
  std::vector<double> particles{500, 1000, 3000, 6000};

  const std::vector<double>& values(SweepParameter p) const;
  std::vector<double>& values(SweepParameter p);
  void validate(const std::string& where, const MissionOptions& base) const;
};

struct EvalConfig {
  std::vector<int> missions{1, 2, 3};  // the paper's mission numbers; mission N is <missions_dir>/missionN.yaml
  std::string missions_dir{"scenes"};
  std::string sonar_path;  // empty = Tritech Gemini 720i defaults
  std::vector<RunMode> modes{RunMode::kLocalization, RunMode::kTracking};
  std::vector<EvalMethod> methods{EvalMethod::kSad, EvalMethod::kSadPrec, EvalMethod::kSadSr, EvalMethod::kSadPrecSr};
  size_t runs{10};  // M runs per (mode, method, mission), >= 1
  uint64_t seed{1};
  // Base options of every run (filter, perception, particle counts, init); mode, observations
  // and seed are set per run. particles 0 = the paper's (3000 localization, 1500 tracking).
  MissionOptions run;
  EvalDefinitions definitions;
  SweepConfig sweep;

  /// Throws Error("<where>.<field>: ...") for the first impossible value.
  void validate(const std::string& where = "eval") const;
};

/// "mission<N>": the key of mission N in results.json and the report.
std::string evalMissionName(int number);
/// <dir>/mission<N>.yaml. Throws Error naming `what` when N < 1 or the file does not exist.
std::string evalMissionPath(int number, const std::string& dir, const std::string& what);
/// Parses "1,2,3" into mission numbers (each >= 1, no duplicates); throws Error naming `what`.
std::vector<int> parseMissionList(const std::string& text, const std::string& what);
/// Parses "localization,tracking" / "PF-SAD,PF-SAD+PRec" (no duplicates); throws naming `what`.
std::vector<RunMode> parseModeList(const std::string& text, const std::string& what);
std::vector<EvalMethod> parseMethodList(const std::string& text, const std::string& what);

/// Reads an eval config YAML. Keys (all optional, strict): missions [1, 2, 3], missions_dir,
/// sonar, modes [localization, tracking], methods [PF-SAD, PF-SAD+PRec], runs, seed,
/// definitions {sample_spacing_m, success_error_m, success_yaw_rad}, sweep {enabled, mode, runs,
/// detector_noise_scale, miss_probability, wrong_region_probability, particles} (lists), run
/// (a run config, see parseRunConfig). Paths are relative to the file.
EvalConfig loadEvalConfig(const std::string& path);
EvalConfig parseEvalConfig(const YAML::Node& root, const std::string& where, const std::string& base_dir);

}  // namespace flsim
