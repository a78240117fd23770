// `flsim eval` end to end on a tiny mission: every file, the same bytes for 1 and 2 threads and
// after --shard + merge, and one clear error line, exit 2 and no output for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "../support/cli_test.h"

namespace fs = std::filesystem;

namespace {

using flsim::testing::readFile;

class EvalCmd : public flsim::testing::CliTest {
 protected:
  EvalCmd() : CliTest("eval") {}
  void SetUp() override {
    CliTest::SetUp();
    fs::create_directories(dir_ / "missions");
    // "Mission 1": a 14 m pass beside the wellhead; a reduced sonar; few particles.
    std::ofstream(dir_ / "missions" / "mission1.yaml") << "scene: " << FLSIM_SOURCE_DIR << "/scenes/plant.yaml\n"
                                                       << "start: {x: 10, y: 2, yaw_deg: 90}\n"
                                                       << "legs:\n  - goto: {x: 10, y: 16}\n";
    std::ofstream(dir_ / "sonar.yaml") << "num_beams: 96\nelevation_rays: 12\n";
    std::ofstream(dir_ / "eval.yaml") << "missions: [1]\nmissions_dir: missions\nsonar: sonar.yaml\nruns: 2\n"
                                      << "run: {particles: 150}\n"
                                      << "sweep: {runs: 1, detector_noise_scale: [1, 4], miss_probability: [0.1],\n"
                                      << "        wrong_region_probability: [0.05], particles: [100]}\n";
  }
  std::string config() const { return "--config '" + (dir_ / "eval.yaml").string() + "'"; }
  void expectCleanError(const std::string& args, const std::string& what, const fs::path& out) {
    EXPECT_EQ(run(args), 2) << args << "\n" << out_ << err_;
    EXPECT_EQ(err_.rfind("flsim: error: ", 0), 0u) << err_;
    EXPECT_NE(err_.find(what), std::string::npos) << "expected '" << what << "' in: " << err_;
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  std::map<std::string, std::string> filesOf(const fs::path& d) {
    std::map<std::string, std::string> m;
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename() != "timing.json") m[e.path().filename().string()] = readFile(e.path());
    return m;
  }
};

TEST_F(EvalCmd, SameBytesForOneAndTwoThreadsAndAfterShardAndMerge) {
  const fs::path a = dir_ / "a", b = dir_ / "b", m = dir_ / "m";
  ASSERT_EQ(run(config() + " --sweep --out '" + a.string() + "'", "--threads 2"), 0) << err_;
  EXPECT_NE(out_.find("PF-SAD+PRec"), std::string::npos) << out_;
  ASSERT_EQ(run(config() + " --sweep --out '" + b.string() + "'", "--threads 1"), 0) << err_;
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(run(config() + " --sweep --shard " + std::to_string(i) + "/2 --out '" +
                  (dir_ / ("s" + std::to_string(i))).string() + "'"),
              0)
        << err_;
  EXPECT_TRUE(fs::exists(dir_ / "s0" / "shard.json"));
  ASSERT_EQ(run("merge --out '" + m.string() + "' '" + (dir_ / "s1").string() + "' '" + (dir_ / "s0").string() + "'"),
            0)
      << err_;
  const auto fa = filesOf(a), fb = filesOf(b), fm = filesOf(m);
  for (const char* f : {"report.md", "results.json", "runs.csv", "samples.csv", "mission1_tracking.png",
                        "mission1_localization.png", "sweep.png"})
    EXPECT_TRUE(fa.count(f)) << f;
  EXPECT_TRUE(fs::exists(a / "timing.json"));
  EXPECT_EQ(fa, fb);
  EXPECT_EQ(fa, fm);
  const nlohmann::json j = nlohmann::json::parse(fa.at("results.json"));
  EXPECT_EQ(j["localization"]["PF-SAD"]["mission1"]["runs"], 2);
  EXPECT_EQ(j["tracking"]["PF-SAD+PRec"]["mission1"]["runs"], 2);
  EXPECT_EQ(j["sweep"]["detector_noise_scale"]["values"].size(), 2u);
  const nlohmann::json t = nlohmann::json::parse(readFile(a / "timing.json"));
  EXPECT_EQ(t["threads"], 2);
  EXPECT_EQ(nlohmann::json::parse(readFile(b / "timing.json"))["threads"], 1);  // as --threads 1 says
  EXPECT_GT(t["wall_time_s"].get<double>(), 0.0);
  // Flags override the config.
  const fs::path c = dir_ / "c";
  ASSERT_EQ(run(config() + " --runs 1 --modes tracking --methods PF-SAD --seed 5 --out '" + c.string() + "'"), 0)
      << err_;
  const nlohmann::json k = nlohmann::json::parse(readFile(c / "results.json"));
  EXPECT_EQ(k["tracking"]["PF-SAD"]["mission1"]["runs"], 1);
  EXPECT_FALSE(k.contains("localization"));
  EXPECT_FALSE(k["tracking"].contains("PF-SAD+PRec"));
  EXPECT_EQ(k["plan"]["seed"], 5);
}

TEST_F(EvalCmd, BadInputGivesOneErrorLineAndNoOutput) {
  const fs::path out = dir_ / "out";
  const std::string o = " --out '" + out.string() + "'";
  expectCleanError(config() + " --missions 1,7" + o, "--missions: unknown mission 7", out);
  expectCleanError(config() + " --missions 1,x" + o, "'x' is not a mission number", out);
  expectCleanError(config() + " --runs 0" + o, "--runs: must be in [1", out);
  expectCleanError(config() + " --shard 2/2" + o, "--shard: need 0 <= i < N", out);
  expectCleanError(config() + " --shard two" + o, "--shard: expected i/N", out);
  expectCleanError(config() + " --methods PF-XYZ" + o, "unknown method 'PF-XYZ'", out);
  expectCleanError(config() + " --modes flying" + o, "--modes", out);
  expectCleanError("--config '" + (dir_ / "nope.yaml").string() + "'" + o, "nope.yaml", out);
  std::ofstream(dir_ / "bad.yaml") << "runs: 2\nrunz: 3\n";
  expectCleanError("--config '" + (dir_ / "bad.yaml").string() + "'" + o, "bad.yaml: runz: unknown key", out);
  std::ofstream(dir_ / "file") << "x";
  expectCleanError(config() + " --out '" + (dir_ / "file" / "sub").string() + "'", "file", dir_ / "file" / "sub");
  expectCleanError("merge --out '" + out.string() + "' '" + (dir_ / "missions").string() + "'", "not an eval shard",
                   out);
  // A lone shard cannot be merged.
  ASSERT_EQ(run(config() + " --modes tracking --runs 1 --shard 0/2 --out '" + (dir_ / "s0").string() + "'"), 0) << err_;
  expectCleanError("merge --out '" + out.string() + "' '" + (dir_ / "s0").string() + "'", "shard 1/2 is missing", out);
  // A damaged shard.json is named, not an internal error or a crash (a run's sample lists of
  // unequal lengths made the merge read past one).
  const fs::path shard_json = dir_ / "s0" / "shard.json";
  const std::string good = readFile(shard_json);
  nlohmann::json j = nlohmann::json::parse(good);
  j["outcomes"][0]["samples_distance_m"].push_back(1.0);
  for (const auto& [bytes, message] : {std::pair{std::string("[]"), std::string("unknown format")},
                                       std::pair{j.dump(), std::string("sample lists differ in length")},
                                       std::pair{std::string("{\"format\": "), std::string("not JSON")}}) {
    std::ofstream(shard_json, std::ios::binary | std::ios::trunc) << bytes;
    expectCleanError("merge --out '" + out.string() + "' '" + (dir_ / "s0").string() + "'", message, out);
  }
  std::ofstream(shard_json, std::ios::binary | std::ios::trunc) << good;
}

// A folder where a figure goes (not only a table) fails before the runs, not after them: only
// the error is printed, and the directory is as it was.
TEST_F(EvalCmd, FolderInTheWayOfAFigureFailsBeforeRunning) {
  for (const char* figure : {"mission1_tracking.png", "mission1_localization_failed.png", "sweep.png"}) {
    const fs::path out = dir_ / "existing";
    fs::remove_all(out);
    fs::create_directories(out / figure);
    EXPECT_EQ(run(config() + " --sweep --out '" + out.string() + "'"), 2) << figure;
    EXPECT_EQ(err_,
              "flsim: error: " + (out / figure).string() + ": cannot move output into place: a folder is in the way\n");
    EXPECT_EQ(out_, "") << figure;
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(out)) names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{figure});
  }
  // A shard's example figures too.
  const fs::path shard = dir_ / "shard";
  fs::create_directories(shard / "examples" / "mission1_example.png");
  EXPECT_EQ(run(config() + " --shard 0/2 --out '" + shard.string() + "'"), 2);
  EXPECT_NE(err_.find("mission1_example.png: cannot move output into place"), std::string::npos) << err_;
  EXPECT_EQ(out_, "");
}

}  // namespace
