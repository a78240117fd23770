// `flsim mission` end to end: a short mission writes every file (and frames), bad input gives
// one clear error line, a non-zero exit and no output directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_test.h"

namespace fs = std::filesystem;

namespace {

using flsim::testing::readFile;

class MissionCmd : public flsim::testing::CliTest {
 protected:
  MissionCmd() : CliTest("mission") {}
  void SetUp() override {
    CliTest::SetUp();
    // A short mission (a 14 m pass beside the wellhead) and a reduced sonar.
    std::ofstream(dir_ / "short.yaml") << "scene: " << FLSIM_SOURCE_DIR << "/scenes/plant.yaml\n"
                                       << "start: {x: 10, y: 2, yaw_deg: 90}\n"
                                       << "legs:\n  - goto: {x: 10, y: 16}\n";
    std::ofstream(dir_ / "sonar.yaml") << "num_beams: 96\nelevation_rays: 12\n";
  }
  std::string base() const {
    return "--mission '" + (dir_ / "short.yaml").string() + "' --sonar '" + (dir_ / "sonar.yaml").string() + "'";
  }
  // One error line naming `what`, exit 2, no output directory.
  void expectCleanError(const std::string& args, const std::string& what) {
    const fs::path out = dir_ / "run";
    EXPECT_EQ(run(args + " --out '" + out.string() + "'"), 2) << args;
    EXPECT_EQ(err_.rfind("flsim: error: ", 0), 0u) << err_;
    EXPECT_NE(err_.find(what), std::string::npos) << "expected '" << what << "' in: " << err_;
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
};

TEST_F(MissionCmd, WritesEveryFileAndFrames) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(run(base() + " --out '" + out.string() + "' --mode tracking --obs sad --particles 300 --seed 3 --frames"),
            0)
      << err_;
  for (const char* f : {"gt.tum", "est.tum", "dr.tum", "steps.csv", "metrics.json", "map.png", "errors.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const nlohmann::json m = nlohmann::json::parse(readFile(out / "metrics.json"));
  EXPECT_EQ(m["mode"], "tracking");
  EXPECT_EQ(m["observations"], "sad");
  EXPECT_EQ(m["particles"], 300);
  EXPECT_EQ(m["seed"], 3);
  size_t frames = 0;
  for (const auto& e : fs::directory_iterator(out / "frames")) frames += e.path().extension() == ".png";
  EXPECT_EQ(frames, m["frames"].get<size_t>());
  EXPECT_NE(out_.find("flsim mission: short, tracking, sad, N = 300, seed 3"), std::string::npos) << out_;
  // Same inputs, same records, whether or not every frame is rendered for --frames (only the
  // last column, `rendered`, may differ: without it frames no asset can appear in are skipped).
  const fs::path again = dir_ / "again";
  ASSERT_EQ(run(base() + " --out '" + again.string() + "' --mode tracking --obs sad --particles 300 --seed 3"), 0);
  const auto withoutRendered = [](const std::string& csv) {
    std::string kept;
    size_t begin = 0;
    while (begin < csv.size()) {
      const size_t end = csv.find('\n', begin);
      const std::string line = csv.substr(begin, end - begin);
      kept += line.substr(0, line.rfind(',')) + "\n";
      begin = end == std::string::npos ? csv.size() : end + 1;
    }
    return kept;
  };
  const std::string steps = readFile(out / "steps.csv");
  ASSERT_NE(steps.find(",rendered\n"), std::string::npos);
  EXPECT_EQ(withoutRendered(steps), withoutRendered(readFile(again / "steps.csv")));
  EXPECT_EQ(readFile(out / "est.tum"), readFile(again / "est.tum"));
}

TEST_F(MissionCmd, BadInputFailsCleanly) {
  expectCleanError("--mission '" + (dir_ / "missing.yaml").string() + "'", "missing.yaml");
  std::ofstream(dir_ / "typo.yaml") << "scene: plant.yaml\nstart: {x: 0, y: 0, yaw_deg: 0}\nlegs: [return]\nlegz: []\n";
  expectCleanError("--mission '" + (dir_ / "typo.yaml").string() + "'", "legz");
  expectCleanError(base() + " --mode lost", "--mode");
  expectCleanError(base() + " --obs prec", "--obs");
  expectCleanError(base() + " --particles 0", "--particles");
  std::ofstream(dir_ / "run.yaml") << "pf: {sad: {eta: -1}}\n";
  expectCleanError(base() + " --config '" + (dir_ / "run.yaml").string() + "'", "pf.sad.eta");
  std::ofstream(dir_ / "bad_sonar.yaml") << "num_beams: 0\n";
  expectCleanError(
      "--mission '" + (dir_ / "short.yaml").string() + "' --sonar '" + (dir_ / "bad_sonar.yaml").string() + "'",
      "num_beams");
}

TEST_F(MissionCmd, UnwritableOutputFailsBeforeRunning) {
  std::ofstream(dir_ / "file") << "x";
  const fs::path out = dir_ / "file" / "run";
  EXPECT_EQ(run(base() + " --out '" + out.string() + "'"), 2);
  EXPECT_EQ(err_.rfind("flsim: error: ", 0), 0u) << err_;
  EXPECT_NE(err_.find("file"), std::string::npos) << err_;
}

// A folder where an output file goes, in an existing --out, fails before the run (not after it):
// nothing is printed but the error, and the directory is as it was.
TEST_F(MissionCmd, FolderInTheWayOfAnOutputFailsBeforeRunning) {
  const fs::path out = dir_ / "existing";
  fs::create_directories(out / "steps.csv");
  EXPECT_EQ(run(base() + " --out '" + out.string() + "'"), 2);
  EXPECT_EQ(err_, "flsim: error: " + (out / "steps.csv").string() +
                      ": cannot move output into place: a folder is in the way\n");
  EXPECT_EQ(out_, "");
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(out)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"steps.csv"});
}

}  // namespace
