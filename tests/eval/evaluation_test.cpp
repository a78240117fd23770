// The evaluation: the plan's order and seeds, byte-identical outputs for any thread count and
// any sharding, the join's checks, the summaries and the computed expected-science sentences.
#include "flsim/eval/evaluation.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>

#include <tbb/global_control.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <cmath>

#include "../mission/mission_test_util.h"
#include "../support/read_file.h"
#include "flsim/eval/eval_report.h"
#include "flsim/util/error.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

using flsim::testing::readFile;

// Every file of a directory (recursively) except timing.json, by relative path.
std::map<std::string, std::string> filesOf(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "timing.json")
      out[fs::relative(e.path(), dir).string()] = readFile(e.path());
  return out;
}

class Evaluation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Two tiny missions (passes beside the wellhead, ~200 frames), numbered 1 and 3.
    a_ = testing::tinyMission().release();
    b_ = testing::setupFromYaml(R"(
scene: plant.yaml
start: {x: 10, y: 16, yaw_deg: -90}
legs:
  - goto: {x: 10, y: 2}
)",
                                "tiny_back")
             .release();
  }
  static void TearDownTestSuite() {
    delete a_;
    delete b_;
  }
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("flsim_eval_" + std::to_string(::getpid()) + "_" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static EvalConfig smallConfig() {
    EvalConfig c;
    c.missions = {1, 3};
    c.runs = 2;
    c.methods = {EvalMethod::kSad, EvalMethod::kSadPrec};
    c.sweep.methods = c.methods;
    c.run.particles = 150;
    c.sweep.enabled = true;
    c.sweep.runs = 1;
    c.sweep.detector_noise_scale = {1, 8};
    c.sweep.miss_probability = {0.1, 0.9};
    c.sweep.wrong_region_probability = {0.05, 0.6};
    c.sweep.particles = {50, 150};
    return c;
  }
  static std::vector<const MissionSetup*> setups() { return {a_, b_}; }

  void writeAll(const EvalResults& r, const fs::path& out) {
    StagedOutput staged(out);
    writeEvalOutputs(r, staged);
    staged.commit();
    // `flsim eval` checks it can place evalOutputNames() before running: every file written is
    // one of them, and the tables are always written.
    expectNamed(out, evalOutputNames(r.plan));
    for (const char* table : {"results.json", "runs.csv", "samples.csv", "report.md", "timing.json"})
      EXPECT_TRUE(fs::is_regular_file(out / table)) << table;
  }
  static void expectNamed(const fs::path& out, const std::vector<std::string>& names) {
    for (const auto& e : fs::recursive_directory_iterator(out))
      if (e.is_regular_file()) {
        const std::string rel = fs::relative(e.path(), out).string();
        EXPECT_NE(std::find(names.begin(), names.end(), rel), names.end()) << rel << " is not among the names checked";
      }
  }

  static MissionSetup *a_, *b_;
  fs::path dir_;
};
MissionSetup* Evaluation::a_ = nullptr;
MissionSetup* Evaluation::b_ = nullptr;

TEST_F(Evaluation, ResettingMethodsAreThePaperRowsWithFlsimsFilterOnTheSameSeeds) {
  EvalConfig c = smallConfig();
  c.methods = {EvalMethod::kSadPrec, EvalMethod::kSadPrecSr};
  const EvalPlan p = makeEvalPlan(c, setups());
  size_t paired = 0;
  for (const EvalJob& a : p.jobs)
    for (const EvalJob& b : p.jobs) {
      if (a.method != EvalMethod::kSadPrec || b.method != EvalMethod::kSadPrecSr || a.mode != b.mode ||
          a.mission != b.mission || a.run != b.run || a.sweep_parameter != b.sweep_parameter ||
          a.sweep_value != b.sweep_value)
        continue;
      EXPECT_EQ(a.seed, b.seed);
      const MissionOptions oa = evalJobOptions(c, a), ob = evalJobOptions(c, b);
      EXPECT_EQ(oa.observations, ObservationSet::kSadPrec);
      EXPECT_EQ(ob.observations, ObservationSet::kSadPrec);
      EXPECT_FALSE(oa.pf.sensor_reset.enabled);
      EXPECT_EQ(oa.pf.sad.outlier_distance, 0.0);
      EXPECT_TRUE(ob.pf.sensor_reset.enabled);
      EXPECT_EQ(ob.pf.sad.outlier_distance, kEvalOutlierDistance);
      ++paired;
    }
  EXPECT_EQ(paired, 2u * 2u * 2u);  // modes x missions x runs of the main table
  // A cap set in the run config is kept.
  c.run.pf.sad.outlier_distance = 5.0;
  const auto sr =
      std::find_if(p.jobs.begin(), p.jobs.end(), [](const EvalJob& j) { return j.method == EvalMethod::kSadPrecSr; });
  ASSERT_NE(sr, p.jobs.end());
  EXPECT_EQ(evalJobOptions(c, *sr).pf.sad.outlier_distance, 5.0);
}

TEST_F(Evaluation, PlanListsEveryRunInOrderWithItsSeed) {
  const EvalConfig c = smallConfig();
  const EvalPlan p = makeEvalPlan(c, setups());
  const size_t main = 2 * 2 * 2 * 2, sweep = 4 * 2 * 2 * 2 * 1;
  ASSERT_EQ(p.jobs.size(), main + sweep);
  std::set<uint64_t> main_seeds;
  for (size_t k = 0; k < p.jobs.size(); ++k) {
    const EvalJob& j = p.jobs[k];
    EXPECT_EQ(j.index, k);
    if (k < main) {
      EXPECT_EQ(j.sweep_parameter, -1);
      main_seeds.insert(j.seed);
      EXPECT_EQ(j.seed, evalRunSeed(c.seed, j.mode, j.method, c.missions[j.mission], j.run, false));
    } else {
      EXPECT_GE(j.sweep_parameter, 0);
      EXPECT_EQ(j.mode, RunMode::kLocalization);
      // Common random numbers: the same seed at every point of the sweep.
      EXPECT_EQ(j.seed, evalRunSeed(c.seed, j.mode, j.method, c.missions[j.mission], j.run, true));
    }
  }
  EXPECT_EQ(main_seeds.size(), main);
  // The first cell is (localization, PF-SAD, mission 1), runs 0 and 1.
  EXPECT_EQ(p.jobs[1].run, 1u);
  EXPECT_EQ(p.jobs[2].mission, 1u);
  EXPECT_EQ(p.jobs[4].method, EvalMethod::kSadPrec);
  EXPECT_EQ(p.jobs[8].mode, RunMode::kTracking);
  // Sweep options: one parameter moves, the rest stay at the base.
  const EvalJob& noisy = p.jobs[main + 1 * 2 * 2];  // detector noise value 8
  ASSERT_EQ(noisy.sweep_parameter, int(SweepParameter::kDetectorNoise));
  ASSERT_EQ(noisy.sweep_value, 1u);
  const MissionOptions o = evalJobOptions(c, noisy);
  EXPECT_DOUBLE_EQ(o.detector.center_noise_px, 8 * c.run.detector.center_noise_px);
  EXPECT_DOUBLE_EQ(o.detector.angle_noise_rad, 8 * c.run.detector.angle_noise_rad);
  EXPECT_DOUBLE_EQ(o.detector.miss_probability, c.run.detector.miss_probability);
  EXPECT_EQ(o.seed, noisy.seed);
  EXPECT_EQ(evalJobOptions(c, p.jobs.back()).particles, 150u);
  // The plan survives its JSON.
  EXPECT_EQ(planJson(planFromJson(planJson(p), "x")), planJson(p));
}

TEST_F(Evaluation, OutputsAreByteIdenticalForAnyThreadCountAndSharding) {
  const EvalConfig c = smallConfig();
  const EvalResults two = joinShards({runEvalShard(c, setups(), ShardSpec{})}, {"two"});
  EvalResults one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = joinShards({runEvalShard(c, setups(), ShardSpec{})}, {"one"});
  }
  writeAll(two, dir_ / "two");
  writeAll(one, dir_ / "one");
  // Shards through their files, given in any order.
  for (int i = 0; i < 3; ++i) {
    StagedOutput s(dir_ / ("shard" + std::to_string(i)));
    const ShardResult shard = runEvalShard(c, setups(), ShardSpec{i, 3});
    writeShard(shard, s);
    s.commit();
    expectNamed(dir_ / ("shard" + std::to_string(i)), shardOutputNames(shard.plan));
  }
  std::vector<ShardResult> shards;
  for (int i : {2, 0, 1}) shards.push_back(readShard(dir_ / ("shard" + std::to_string(i))));
  writeAll(joinShards(std::move(shards), {"s2", "s0", "s1"}), dir_ / "merged");

  const auto a = filesOf(dir_ / "two"), b = filesOf(dir_ / "one"), m = filesOf(dir_ / "merged");
  for (const char* f : {"results.json", "runs.csv", "samples.csv", "report.md", "mission1_tracking.png",
                        "mission3_tracking.png", "mission1_localization.png", "sweep.png"})
    EXPECT_TRUE(a.count(f)) << f;
  EXPECT_TRUE(fs::exists(dir_ / "two" / "timing.json"));
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs between 1 and 2 threads";
    ASSERT_TRUE(m.count(name)) << name;
    EXPECT_TRUE(bytes == m.at(name)) << name << " differs after sharding";
  }
  EXPECT_EQ(a.size(), m.size());
  // Every run is in runs.csv, every main run's samples in samples.csv.
  const std::string runs = a.at("runs.csv");
  EXPECT_EQ(size_t(std::count(runs.begin(), runs.end(), '\n')), 1 + two.plan.jobs.size());
  size_t samples = 0;
  for (const RunOutcome& o : two.outcomes) samples += o.scores.distance_m.size();
  const std::string sc = a.at("samples.csv");
  EXPECT_EQ(size_t(std::count(sc.begin(), sc.end(), '\n')), 1 + samples);
  EXPECT_GT(samples, 16u * 10u);  // each tiny mission is 14 m long

  // results.json: the issue's shape, consistent with the runs.
  const nlohmann::json j = nlohmann::json::parse(a.at("results.json"));
  for (const char* mode : {"localization", "tracking"})
    for (const char* method : {"PF-SAD", "PF-SAD+PRec"})
      for (const char* mission : {"mission1", "mission3"}) {
        const nlohmann::json& cell = j.at(mode).at(method).at(mission);
        EXPECT_EQ(cell.at("runs"), 2);
        const RunMode rm = parseRunMode(mode, "");
        const EvalMethod om = parseEvalMethod(method, "");
        size_t ok = 0;
        for (const RunOutcome& o : two.outcomes) {
          const EvalJob& job = two.plan.jobs[o.job];
          ok += job.sweep_parameter < 0 && job.mode == rm && job.method == om &&
                two.plan.missions[job.mission] == (std::string(mission) == "mission1" ? 1 : 3) && o.scores.success;
        }
        EXPECT_EQ(cell.at("successes").get<size_t>(), ok);
        EXPECT_DOUBLE_EQ(cell.at("success_rate").get<double>(), double(ok) / 2.0);
      }
  EXPECT_EQ(j.at("paper").at("localization").at("PF-SAD").at("mission3").at("success_rate"), 0.5);
  EXPECT_EQ(j.at("sweep").at("particles").at("values").size(), 2u);
  EXPECT_EQ(j.at("sweep").at("particles").at("PF-SAD").at("mission1").at("success_rate").size(), 2u);
  // Tracking on a mission with an asset in view works: most runs succeed.
  EXPECT_GE(j.at("tracking").at("PF-SAD+PRec").at("mission1").at("success_rate").get<double>(), 0.5);
}

TEST_F(Evaluation, JoinRefusesIncompleteOrMismatchedShards) {
  EvalConfig c = smallConfig();
  c.sweep.enabled = false;
  c.modes = {RunMode::kTracking};
  c.runs = 1;
  const ShardResult s0 = runEvalShard(c, setups(), ShardSpec{0, 2});
  const ShardResult s1 = runEvalShard(c, setups(), ShardSpec{1, 2});
  auto error = [](std::vector<ShardResult> v, std::vector<std::string> n) -> std::string {
    try {
      joinShards(std::move(v), n);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error({s0}, {"a"}).find("shard 1/2 is missing"), std::string::npos);
  EXPECT_NE(error({s0, s0}, {"a", "b"}).find("given twice"), std::string::npos);
  c.seed = 2;
  const ShardResult other = runEvalShard(c, setups(), ShardSpec{1, 2});
  EXPECT_NE(error({s0, other}, {"a", "b"}).find("b: was written with another eval config"), std::string::npos);
  const ShardResult whole = runEvalShard(c, setups(), ShardSpec{0, 1});
  EXPECT_NE(error({s0, whole}, {"a", "b"}).find("is one of 2"), std::string::npos);
  EXPECT_NO_THROW(joinShards({s1, s0}, {"b", "a"}));
  EXPECT_THROW(readShard(dir_ / "nothing"), Error);
}

TEST_F(Evaluation, FailureClassesFollowTheFinalPose) {
  const Scene& scene = a_->scene();
  const Vector3 w = scene.assets[scene.assetIndex("wellhead")].pose().translation();
  // The truth 9 m east of the wellhead, heading north; the last sample out of bounds.
  const Pose2 truth{w.x() + 9.0, w.y(), kPi / 2};
  RunScores s;
  s.distance_m = {1.0};
  s.position_error_m = {5.0};
  s.yaw_error_rad = {0.0};
  const EvalDefinitions d;
  auto rotated = [&](double phi) {  // the truth rigidly rotated by phi about the wellhead
    return Pose2{w.x() + 9.0 * std::cos(phi), w.y() + 9.0 * std::sin(phi), truth.yaw + phi};
  };
  EXPECT_EQ(classifyFailure(scene, s, truth, rotated(kPi), d), "mirrored twin");
  EXPECT_EQ(classifyFailure(scene, s, truth, rotated(kPi - degToRad(15)), d), "mirrored twin");
  EXPECT_EQ(classifyFailure(scene, s, truth, rotated(kPi / 2), d), "rotated about wellhead");
  // Same place on the circle, heading inconsistent with a rotation: lost.
  Pose2 bad = rotated(kPi / 2);
  bad.yaw += 1.0;
  EXPECT_EQ(classifyFailure(scene, s, truth, bad, d), "lost");
  EXPECT_EQ(classifyFailure(scene, s, truth, Pose2{truth.x + 1.5, truth.y, truth.yaw}, d), "near miss");
  RunScores yaw = s;
  yaw.position_error_m = {0.3};
  EXPECT_EQ(classifyFailure(scene, yaw, truth, Pose2{truth.x, truth.y, truth.yaw + 0.5}, d), "yaw only");
}

// Hand-made outcomes: the summaries and the sentences follow the numbers.
EvalResults syntheticResults(size_t sad_m3_successes, size_t prec_failures) {
  EvalResults r;
  EvalPlan& p = r.plan;
  p.missions = {3};
  p.mission_files = {"m3.yaml"};
  p.mission_distance_m = {10};
  p.mission_duration_s = {20};
  p.mission_assets = {{"cover"}};
  p.modes = {RunMode::kLocalization};
  p.methods = {EvalMethod::kSad, EvalMethod::kSadPrec};
  p.runs = 10;
  p.seed = 1;
  EvalConfig c;
  c.missions = {3};
  c.modes = p.modes;
  c.runs = 10;
  p.jobs.clear();
  for (size_t k = 0; k < 20; ++k) {
    EvalJob j;
    j.index = k;
    j.method = k < 10 ? EvalMethod::kSad : EvalMethod::kSadPrec;
    j.run = k % 10;
    p.jobs.push_back(j);
    RunOutcome o;
    o.job = k;
    const bool ok = k < 10 ? j.run < sad_m3_successes : j.run >= prec_failures;
    o.scores.distance_m = {1, 2, 3};
    o.scores.position_error_m = ok ? std::vector<double>{5, 0.2, 0.4} : std::vector<double>{0.2, 0.3, 9};
    o.scores.yaw_error_rad = {0.0, 0.01, -0.02};
    o.scores.success = ok;
    o.scores.convergence_sample = ok ? 1 : -1;
    o.scores.convergence_distance_m = ok ? 2 : -1;
    o.failure = ok ? "" : "mirrored twin";
    r.outcomes.push_back(o);
  }
  r.render_time_s = {0};
  return r;
}

TEST(EvalReport, SummariesPoolTheConvergedTailsOfSuccessfulRuns) {
  const EvalResults r = syntheticResults(4, 0);
  const CellSummary sad = *summarizeCell(r, RunMode::kLocalization, EvalMethod::kSad, 0);
  EXPECT_EQ(sad.runs, 10u);
  EXPECT_EQ(sad.successes, 4u);
  EXPECT_DOUBLE_EQ(sad.success_rate, 0.4);
  EXPECT_NEAR(*sad.accuracy_mean_m, 0.3, 1e-12);  // tails {0.2, 0.4} of the 4 successes
  EXPECT_NEAR(*sad.accuracy_std_m, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(*sad.convergence_median_m, 2.0);
  EXPECT_EQ(sad.failures.at("mirrored twin"), 6u);
  EXPECT_DOUBLE_EQ(sad.position_error_max_m, 9.0);
  EXPECT_DOUBLE_EQ(sad.position_error_min_m, 0.2);
  EXPECT_DOUBLE_EQ(sad.yaw_error_min_rad, -0.02);
  EXPECT_FALSE(summarizeCell(r, RunMode::kTracking, EvalMethod::kSad, 0).has_value());
  const auto paper = paperTableI(EvalMethod::kSadPrec, 3);
  ASSERT_TRUE(paper.has_value());
  EXPECT_DOUBLE_EQ(paper->accuracy_mean_m, 0.34);
  EXPECT_FALSE(paperTableI(EvalMethod::kSad, 4).has_value());
  // Wilson 95 % intervals (reference values from the closed form).
  EXPECT_NEAR(sad.success_ci95_low, 0.1682, 1e-4);
  EXPECT_NEAR(sad.success_ci95_high, 0.6873, 1e-4);
  EXPECT_NEAR(wilsonInterval95(0, 10).second, 0.2775, 1e-4);
  EXPECT_DOUBLE_EQ(wilsonInterval95(10, 10).second, 1.0);
  EXPECT_NEAR(wilsonInterval95(10, 10).first, 0.7225, 1e-4);
}

TEST(EvalReport, ExpectedScienceSentencesFollowTheNumbers) {
  const auto agree = expectedScienceFindings(syntheticResults(5, 0));
  ASSERT_GE(agree.size(), 2u);
  EXPECT_NE(agree[0].find("5/10 (50 %)"), std::string::npos) << agree[0];
  EXPECT_NE(agree[0].find("expected about half: yes."), std::string::npos) << agree[0];
  EXPECT_NE(agree[0].find("(95 % interval 24-76 %; paper 50 %, inside it)"), std::string::npos) << agree[0];
  EXPECT_NE(agree[0].find("5 mirrored twin"), std::string::npos) << agree[0];
  EXPECT_NE(agree[1].find("expected success in all runs: yes."), std::string::npos) << agree[1];
  bool why = false;
  for (const std::string& f : agree)
    why |= f.find(
               "PF-SAD: of its 5 failed localizations, 5 ended on a rigid rotation of the true pose about an asset "
               "(5 of them the mirrored twin)") != std::string::npos;
  EXPECT_TRUE(why);
  const auto disagree = expectedScienceFindings(syntheticResults(0, 3));
  EXPECT_NE(disagree[0].find("expected about half: no, fewer."), std::string::npos) << disagree[0];
  EXPECT_NE(disagree[1].find("7/10"), std::string::npos) << disagree[1];
  EXPECT_NE(disagree[1].find("expected success in all runs: no"), std::string::npos) << disagree[1];
  const std::string md = reportMarkdown(syntheticResults(0, 3));
  EXPECT_NE(md.find("| PF-SAD | 0/10 (0 %) [50 %] | - [4.95 ± 4.84] |"), std::string::npos) << md;
  EXPECT_NE(md.find("expected about half: no, fewer."), std::string::npos);
}

}  // namespace
}  // namespace flsim
