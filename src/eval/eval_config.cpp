#include "flsim/eval/eval_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "flsim/util/error.h"
#include "flsim/util/yaml_reader.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> splitList(const std::string& text, const std::string& what) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    require(!item.empty(), what + ": empty item in '" + text + "'");
    out.push_back(item);
  }
  require(!out.empty(), what + ": empty list");
  require(text.find_last_not_of(" \t") == std::string::npos || text[text.find_last_not_of(" \t")] != ',',
          what + ": empty item in '" + text + "'");  // (getline yields none after a trailing comma)
  return out;
}

void positive(double v, const std::string& where) {
  require(std::isfinite(v) && v > 0.0, where + ": must be a finite number > 0, got " + formatNumber(v));
}

template <typename T>
void noDuplicates(const std::vector<T>& v, const std::string& where) {
  for (size_t i = 0; i < v.size(); ++i)
    for (size_t j = 0; j < i; ++j) require(!(v[i] == v[j]), where + ": listed twice");
}

std::vector<std::string> stringList(YamlMap& m, const std::string& key) {
  const YAML::Node n = m.child(key);
  require(n.IsSequence() && n.size() > 0, m.where(key) + ": expected a non-empty list");
  std::vector<std::string> out;
  for (size_t i = 0; i < n.size(); ++i) {
    require(n[i].IsScalar(), m.where(key) + "[" + std::to_string(i) + "]: expected a scalar");
    out.push_back(n[i].Scalar());
  }
  return out;
}

}  // namespace

const char* evalMethodName(EvalMethod method) {
  switch (method) {
    case EvalMethod::kSad:
      return "PF-SAD";
    case EvalMethod::kSadPrec:
      return "PF-SAD+PRec";
    case EvalMethod::kSadSr:
      return "PF-SAD+SR";
    case EvalMethod::kSadPrecSr:
      return "PF-SAD+PRec+SR";
  }
  return "?";
}

ObservationSet methodObservations(EvalMethod method) {
  return method == EvalMethod::kSad || method == EvalMethod::kSadSr ? ObservationSet::kSad : ObservationSet::kSadPrec;
}

bool methodResets(EvalMethod method) {
  return method == EvalMethod::kSadSr || method == EvalMethod::kSadPrecSr;
}

EvalMethod paperMethod(EvalMethod method) {
  return methodObservations(method) == ObservationSet::kSad ? EvalMethod::kSad : EvalMethod::kSadPrec;
}

EvalMethod parseEvalMethod(const std::string& text, const std::string& what) {
  const std::string t = lower(trim(text));
  if (t == "pf-sad" || t == "sad") return EvalMethod::kSad;
  if (t == "pf-sad+prec" || t == "pf-(sad+prec)" || t == "sad+prec") return EvalMethod::kSadPrec;
  if (t == "pf-sad+sr" || t == "sad+sr") return EvalMethod::kSadSr;
  if (t == "pf-sad+prec+sr" || t == "pf-(sad+prec)+sr" || t == "sad+prec+sr") return EvalMethod::kSadPrecSr;
  throw Error(what + ": unknown method '" + text + "' (PF-SAD, PF-SAD+PRec, PF-SAD+SR or PF-SAD+PRec+SR)");
}

void EvalDefinitions::validate(const std::string& where) const {
  positive(sample_spacing_m, where + ".sample_spacing_m");
  positive(success_error_m, where + ".success_error_m");
  positive(success_yaw_rad, where + ".success_yaw_rad");
  require(success_yaw_rad <= kPi, where + ".success_yaw_rad: must be <= pi, got " + formatNumber(success_yaw_rad));
}

const char* sweepParameterName(SweepParameter p) {
  switch (p) {
    case SweepParameter::kDetectorNoise:
      return "detector_noise_scale";
    case SweepParameter::kMissProbability:
      return "miss_probability";
    case SweepParameter::kWrongRegionProbability:
      return "wrong_region_probability";
    case SweepParameter::kParticles:
      return "particles";
  }
  return "?";
}

const char* sweepParameterLabel(SweepParameter p) {
  switch (p) {
    case SweepParameter::kDetectorNoise:
      return "detector centre and angle noise [x default]";
    case SweepParameter::kMissProbability:
      return "detector miss probability [-]";
    case SweepParameter::kWrongRegionProbability:
      return "PRec wrong-region probability [-]";
    case SweepParameter::kParticles:
      return "particles [-]";
  }
  return "?";
}

const std::vector<double>& SweepConfig::values(SweepParameter p) const {
  switch (p) {
    case SweepParameter::kDetectorNoise:
      return detector_noise_scale;
    case SweepParameter::kMissProbability:
      return miss_probability;
    case SweepParameter::kWrongRegionProbability:
      return wrong_region_probability;
    case SweepParameter::kParticles:
      return particles;
  }
  return particles;
}

std::vector<double>& SweepConfig::values(SweepParameter p) {
  return const_cast<std::vector<double>&>(static_cast<const SweepConfig&>(*this).values(p));
}

void SweepConfig::validate(const std::string& where, const MissionOptions& base) const {
  require(runs >= 1 && runs <= 100000, where + ".runs: must be in [1, 100000], got " + std::to_string(runs));
  require(!methods.empty(), where + ".methods: empty list");
  for (int k = 0; k < kNumSweepParameters; ++k) {
    const SweepParameter p = SweepParameter(k);
    const std::string w = where + "." + sweepParameterName(p);
    const std::vector<double>& v = values(p);
    require(!v.empty(), w + ": empty list");
    noDuplicates(v, w);
    for (double x : v) {
      require(std::isfinite(x) && x >= 0.0, w + ": values must be finite and >= 0, got " + formatNumber(x));
      if (p == SweepParameter::kDetectorNoise) require(x <= 100.0, w + ": at most 100, got " + formatNumber(x));
      if (p == SweepParameter::kMissProbability)
        require(x <= 1.0, w + ": a probability must be <= 1, got " + formatNumber(x));
      if (p == SweepParameter::kWrongRegionProbability)
        require(x + base.place.none_probability <= 1.0,
                w + ": value + place_recognizer.none_probability must be <= 1, got " + formatNumber(x));
      if (p == SweepParameter::kParticles)
        require(x >= 1.0 && x <= 1e6 && x == std::floor(x),
                w + ": particle counts must be whole numbers in [1, 1000000], got " + formatNumber(x));
    }
  }
}

void EvalConfig::validate(const std::string& where) const {
  require(!missions.empty(), where + ".missions: empty list");
  for (int n : missions) require(n >= 1, where + ".missions: mission numbers start at 1, got " + std::to_string(n));
  noDuplicates(missions, where + ".missions");
  require(!modes.empty(), where + ".modes: empty list");
  noDuplicates(modes, where + ".modes");
  require(!methods.empty(), where + ".methods: empty list");
  noDuplicates(methods, where + ".methods");
  require(runs >= 1 && runs <= 100000, where + ".runs: must be in [1, 100000], got " + std::to_string(runs));
  run.validate(where + ".run");
  definitions.validate(where + ".definitions");
  sweep.validate(where + ".sweep", run);  // (a file's sweep values are checked even while it is off)
}

std::string evalMissionName(int number) {
  return "mission" + std::to_string(number);
}

std::string evalMissionPath(int number, const std::string& dir, const std::string& what) {
  require(number >= 1, what + ": mission numbers start at 1, got " + std::to_string(number));
  const fs::path p = fs::path(dir) / (evalMissionName(number) + ".yaml");
  std::error_code ec;
  require(fs::is_regular_file(p, ec),
          what + ": unknown mission " + std::to_string(number) + " (no file " + p.string() + ")");
  return p.string();
}

std::vector<int> parseMissionList(const std::string& text, const std::string& what) {
  std::vector<int> out;
  for (const std::string& item : splitList(text, what)) {
    size_t used = 0;
    long n = -1;
    try {
      n = std::stol(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    require(used == item.size() && n >= 1 && n <= 1000000,
            what + ": '" + item + "' is not a mission number (1, 2, 3, ...)");
    out.push_back(int(n));
  }
  noDuplicates(out, what);
  return out;
}

std::vector<RunMode> parseModeList(const std::string& text, const std::string& what) {
  std::vector<RunMode> out;
  for (const std::string& item : splitList(text, what)) out.push_back(parseRunMode(item, what));
  noDuplicates(out, what);
  return out;
}

std::vector<EvalMethod> parseMethodList(const std::string& text, const std::string& what) {
  std::vector<EvalMethod> out;
  for (const std::string& item : splitList(text, what)) out.push_back(parseEvalMethod(item, what));
  noDuplicates(out, what);
  return out;
}

EvalConfig parseEvalConfig(const YAML::Node& root, const std::string& where, const std::string& base_dir) {
  EvalConfig c;
  YamlMap m(root, where);
  auto relative = [&](const std::string& p) {
    return fs::path(p).is_absolute() || base_dir.empty() ? p : (fs::path(base_dir) / p).string();
  };
  if (m.has("missions")) {
    c.missions.clear();
    const YAML::Node n = m.child("missions");
    require(n.IsSequence() && n.size() > 0, m.where("missions") + ": expected a non-empty list of mission numbers");
    for (size_t i = 0; i < n.size(); ++i) {
      const double v = yamlNumber(n[i], m.where("missions") + "[" + std::to_string(i) + "]");
      require(v >= 1 && v == std::floor(v) && v <= 1e6,
              m.where("missions") + "[" + std::to_string(i) + "]: not a mission number: " + formatNumber(v));
      c.missions.push_back(int(v));
    }
  }
  if (m.has("missions_dir")) c.missions_dir = relative(m.string("missions_dir"));
  if (m.has("sonar")) c.sonar_path = relative(m.string("sonar"));
  if (m.has("modes")) {
    c.modes.clear();
    for (const std::string& s : stringList(m, "modes")) c.modes.push_back(parseRunMode(s, m.where("modes")));
  }
  if (m.has("methods")) {
    c.methods.clear();
    for (const std::string& s : stringList(m, "methods")) c.methods.push_back(parseEvalMethod(s, m.where("methods")));
  }
  c.runs = size_t(m.integer("runs", long(c.runs)));
  if (m.has("seed")) c.seed = uint64_t(m.integer("seed", 1));
  if (m.has("definitions")) {
    YamlMap d(m.child("definitions"), m.where("definitions"));
    c.definitions.sample_spacing_m = d.number("sample_spacing_m", c.definitions.sample_spacing_m);
    c.definitions.success_error_m = d.number("success_error_m", c.definitions.success_error_m);
    c.definitions.success_yaw_rad = d.number("success_yaw_rad", c.definitions.success_yaw_rad);
    d.finish();
  }
  if (m.has("sweep")) {
    YamlMap s(m.child("sweep"), m.where("sweep"));
    c.sweep.enabled = s.boolean("enabled", c.sweep.enabled);
    if (s.has("mode")) c.sweep.mode = parseRunMode(s.string("mode"), s.where("mode"));
    c.sweep.runs = size_t(s.integer("runs", long(c.sweep.runs)));
    if (s.has("methods")) {
      c.sweep.methods.clear();
      for (const std::string& v : stringList(s, "methods"))
        c.sweep.methods.push_back(parseEvalMethod(v, s.where("methods")));
      noDuplicates(c.sweep.methods, s.where("methods"));
    }
    for (int k = 0; k < kNumSweepParameters; ++k) {
      const SweepParameter p = SweepParameter(k);
      if (s.has(sweepParameterName(p))) c.sweep.values(p) = s.numbers(sweepParameterName(p));
    }
    s.finish();
  }
  if (m.has("run")) c.run = parseRunConfig(m.child("run"), m.where("run"));
  m.finish();
  // Named as YamlMap names a file's keys' parts: "eval.yaml: eval.runs", not "eval.yaml:.runs".
  c.validate(!where.empty() && where.back() == ':' ? where + " eval" : where);
  return c;
}

EvalConfig loadEvalConfig(const std::string& path) {
  return parseEvalConfig(loadYamlFile(path), path + ":", fs::path(path).parent_path().string());
}

}  // namespace flsim
