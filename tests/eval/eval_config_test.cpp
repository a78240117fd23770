// The eval config: the paper's defaults, strict YAML, clear errors, list flags, seeds.
#include "flsim/eval/eval_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "flsim/eval/evaluation.h"
#include "flsim/util/error.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(EvalConfig, DefaultsAreThePapersProtocol) {
  const EvalConfig c;
  EXPECT_EQ(c.missions, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(c.runs, 10u);
  EXPECT_EQ(c.modes.size(), 2u);
  // The paper's two rows, then the same observations with flsim's filter additions.
  EXPECT_EQ(c.methods, (std::vector<EvalMethod>{EvalMethod::kSad, EvalMethod::kSadPrec, EvalMethod::kSadSr,
                                                EvalMethod::kSadPrecSr}));
  EXPECT_EQ(c.sweep.methods, (std::vector<EvalMethod>{EvalMethod::kSadSr, EvalMethod::kSadPrecSr}));
  EXPECT_DOUBLE_EQ(c.definitions.sample_spacing_m, 1.0);
  EXPECT_DOUBLE_EQ(c.definitions.success_error_m, 1.0);
  EXPECT_DOUBLE_EQ(c.definitions.success_yaw_rad, 0.1);
  EXPECT_FALSE(c.sweep.enabled);
  EXPECT_EQ(c.sweep.runs, 5u);
  MissionOptions o = c.run;
  o.mode = RunMode::kLocalization;
  EXPECT_EQ(o.effectiveParticles(), 3000u);
  EXPECT_DOUBLE_EQ(o.effectiveInitRadius(), 100.0);
  o.mode = RunMode::kTracking;
  EXPECT_EQ(o.effectiveParticles(), 1500u);
  EXPECT_DOUBLE_EQ(o.effectiveInitRadius(), 1.0);
  EXPECT_NO_THROW(c.validate());
}

TEST(EvalConfig, ReadsEveryKeyAndRejectsUnknownOnes) {
  const YAML::Node n = YAML::Load(R"(
missions: [3, 1]
missions_dir: m
modes: [tracking]
methods: [PF-SAD+PRec]
runs: 4
seed: 9
definitions: {sample_spacing_m: 2, success_error_m: 0.5, success_yaw_rad: 0.05}
sweep: {enabled: true, runs: 2, mode: tracking, methods: [PF-SAD], miss_probability: [0, 0.5], particles: [100, 200]}
run: {particles: 700, detector: {miss_probability: 0.2}}
)");
  const EvalConfig c = parseEvalConfig(n, "e.yaml:", "/base");
  EXPECT_EQ(c.missions, (std::vector<int>{3, 1}));
  EXPECT_EQ(c.missions_dir, "/base/m");
  EXPECT_EQ(c.modes, (std::vector<RunMode>{RunMode::kTracking}));
  EXPECT_EQ(c.methods, (std::vector<EvalMethod>{EvalMethod::kSadPrec}));
  EXPECT_EQ(c.runs, 4u);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_DOUBLE_EQ(c.definitions.sample_spacing_m, 2.0);
  EXPECT_DOUBLE_EQ(c.definitions.success_error_m, 0.5);
  EXPECT_DOUBLE_EQ(c.definitions.success_yaw_rad, 0.05);
  EXPECT_TRUE(c.sweep.enabled);
  EXPECT_EQ(c.sweep.runs, 2u);
  EXPECT_EQ(c.sweep.methods, (std::vector<EvalMethod>{EvalMethod::kSad}));
  EXPECT_EQ(c.sweep.mode, RunMode::kTracking);
  EXPECT_EQ(c.sweep.miss_probability, (std::vector<double>{0, 0.5}));
  EXPECT_EQ(c.sweep.particles, (std::vector<double>{100, 200}));
  EXPECT_EQ(c.sweep.detector_noise_scale, SweepConfig{}.detector_noise_scale);
  EXPECT_EQ(c.run.particles, 700u);
  EXPECT_DOUBLE_EQ(c.run.detector.miss_probability, 0.2);

  EXPECT_NE(errorOf([] { parseEvalConfig(YAML::Load("runz: 3"), "e.yaml:", ""); }).find("e.yaml: runz: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              parseEvalConfig(YAML::Load("sweep: {partciles: [1]}"), "e.yaml:", "");
            }).find("sweep.partciles: unknown key"),
            std::string::npos);
  EXPECT_NE(
      errorOf([] { parseEvalConfig(YAML::Load("runs: 0"), "e.yaml:", ""); }).find("e.yaml: eval.runs: must be in [1"),
      std::string::npos);
  // A file's sweep values are checked while the sweep is off too (else `--sweep` found them,
  // naming no file).
  EXPECT_NE(errorOf([] {
              parseEvalConfig(YAML::Load("sweep: {miss_probability: [2]}"), "e.yaml:", "");
            }).find("e.yaml: eval.sweep.miss_probability"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseEvalConfig(YAML::Load("methods: [PF-XYZ]"), "e.yaml:", ""); }).find("PF-XYZ"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseEvalConfig(YAML::Load("missions: [1, 1]"), "e.yaml:", ""); }).find("listed twice"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              parseEvalConfig(YAML::Load("definitions: {success_error_m: .nan}"), "e.yaml:", "");
            }).find("success_error_m"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              parseEvalConfig(YAML::Load("sweep: {enabled: true, miss_probability: [0.5, 1.5]}"), "e.yaml:", "");
            }).find("miss_probability: a probability must be <= 1, got 1.5"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              parseEvalConfig(YAML::Load("sweep: {enabled: true, particles: [10.5]}"), "e.yaml:", "");
            }).find("particles"),
            std::string::npos);
  EXPECT_NE(
      errorOf([] { parseEvalConfig(YAML::Load("run: {pf: {prec: {alpha: 0.5}}}"), "e.yaml:", ""); }).find("alpha"),
      std::string::npos);
}

TEST(EvalConfig, ListFlagsParseAndFailClearly) {
  EXPECT_EQ(parseMissionList("1, 3", "--missions"), (std::vector<int>{1, 3}));
  EXPECT_NE(errorOf([] { parseMissionList("1,x", "--missions"); }).find("--missions: 'x' is not a mission number"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseMissionList("0", "--missions"); }).find("'0'"), std::string::npos);
  EXPECT_NE(errorOf([] { parseMissionList("2,2", "--missions"); }).find("listed twice"), std::string::npos);
  EXPECT_NE(errorOf([] { parseMissionList("1,,2", "--missions"); }).find("empty item"), std::string::npos);
  EXPECT_EQ(parseMethodList("sad+prec,PF-SAD", "--methods"),
            (std::vector<EvalMethod>{EvalMethod::kSadPrec, EvalMethod::kSad}));
  EXPECT_EQ(parseEvalMethod("PF-(SAD+PRec)", "m"), EvalMethod::kSadPrec);
  EXPECT_EQ(parseEvalMethod("pf-sad+sr", "m"), EvalMethod::kSadSr);
  EXPECT_EQ(parseEvalMethod("PF-SAD+PRec+SR", "m"), EvalMethod::kSadPrecSr);
  for (EvalMethod m : {EvalMethod::kSad, EvalMethod::kSadPrec, EvalMethod::kSadSr, EvalMethod::kSadPrecSr})
    EXPECT_EQ(parseEvalMethod(evalMethodName(m), "m"), m);
  EXPECT_STREQ(evalMethodName(EvalMethod::kSad), "PF-SAD");
  EXPECT_EQ(parseModeList("tracking", "--modes"), (std::vector<RunMode>{RunMode::kTracking}));
  EXPECT_THROW(parseModeList("tracking,flying", "--modes"), Error);
}

TEST(EvalConfig, MissionNumbersResolveToFilesOrFailNamingThem) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("flsim_evalcfg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "mission2.yaml") << "x: 1\n";
  EXPECT_EQ(evalMissionPath(2, dir.string(), "--missions"), (dir / "mission2.yaml").string());
  const std::string e = errorOf([&] { evalMissionPath(7, dir.string(), "--missions"); });
  EXPECT_NE(e.find("--missions: unknown mission 7"), std::string::npos) << e;
  EXPECT_NE(e.find("mission7.yaml"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(EvalConfig, EveryRunHasItsOwnSeed) {
  std::set<uint64_t> seeds;
  size_t n = 0;
  for (RunMode mode : {RunMode::kLocalization, RunMode::kTracking})
    for (EvalMethod m : {EvalMethod::kSad, EvalMethod::kSadPrec})
      for (int mission = 1; mission <= 3; ++mission)
        for (size_t run = 0; run < 50; ++run)
          for (bool sweep : {false, true}) {
            seeds.insert(evalRunSeed(1, mode, m, mission, run, sweep));
            ++n;
          }
  EXPECT_EQ(seeds.size(), n);
  EXPECT_NE(evalRunSeed(1, RunMode::kTracking, EvalMethod::kSad, 1, 0, false),
            evalRunSeed(2, RunMode::kTracking, EvalMethod::kSad, 1, 0, false));
  EXPECT_EQ(evalRunSeed(5, RunMode::kTracking, EvalMethod::kSad, 2, 3, false),
            evalRunSeed(5, RunMode::kTracking, EvalMethod::kSad, 2, 3, false));
}

}  // namespace
}  // namespace flsim
