// `flsim trajectory` end to end: files by extension, determinism, one-line errors and no
// output on bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/cli_test.h"

namespace fs = std::filesystem;

namespace {

using flsim::testing::readFile;

class TrajectoryCmd : public flsim::testing::CliTest {
 protected:
  TrajectoryCmd() : CliTest("trajectory") {}
  std::string p(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
};

TEST_F(TrajectoryCmd, WritesTruthDeadReckoningAndMap) {
  ASSERT_EQ(run("--mission scenes/mission2.yaml --out " + p("gt.tum") + " --dr " + p("dr.csv") + " --seed 4 --plot " +
                p("map.png")),
            0)
      << err_;
  EXPECT_NE(out_.find("dead reckoning (seed 4)"), std::string::npos) << out_;
  const std::string tum = readFile(dir_ / "gt.tum");
  std::istringstream first(tum.substr(0, tum.find('\n')));
  int fields = 0;
  for (std::string f; first >> f;) ++fields;
  EXPECT_EQ(fields, 8);
  EXPECT_GT(std::count(tum.begin(), tum.end(), '\n'), 3000);
  EXPECT_EQ(readFile(dir_ / "dr.csv").substr(0, 24), "t_s,x_m,y_m,z_m,yaw_rad\n");
  EXPECT_GT(fs::file_size(dir_ / "map.png"), 10000u);
  // Same mission and seed: byte-identical files; another seed: different dead reckoning.
  ASSERT_EQ(run("--mission scenes/mission2.yaml --out " + p("gt2.tum") + " --dr " + p("dr2.csv") + " --seed 4"), 0);
  EXPECT_EQ(readFile(dir_ / "gt2.tum"), tum);
  EXPECT_EQ(readFile(dir_ / "dr2.csv"), readFile(dir_ / "dr.csv"));
  ASSERT_EQ(run("--mission scenes/mission2.yaml --out " + p("gt3.tum") + " --dr " + p("dr3.csv") + " --seed 5"), 0);
  EXPECT_EQ(readFile(dir_ / "gt3.tum"), tum);
  EXPECT_NE(readFile(dir_ / "dr3.csv"), readFile(dir_ / "dr.csv"));
}

TEST_F(TrajectoryCmd, BadInputFailsWithOneLineAndNoOutput) {
  std::ofstream(dir_ / "bad.yaml") << "scene: " << FLSIM_SOURCE_DIR << "/scenes/plant.yaml\n"
                                   << "start: {x: 0, y: -20}\nlegs:\n  - inspect: {asset: wellhead, standof_m: 7}\n";
  EXPECT_EQ(run("--mission " + p("bad.yaml") + " --out " + p("gt.tum")), 2);
  EXPECT_NE(err_.find("flsim: error: "), std::string::npos) << err_;
  EXPECT_NE(err_.find("legs[0].inspect.standof_m: unknown key"), std::string::npos) << err_;
  EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "gt.tum"));

  std::ofstream(dir_ / "asset.yaml") << "scene: " << FLSIM_SOURCE_DIR << "/scenes/plant.yaml\n"
                                     << "start: {x: 0, y: -20}\nlegs:\n  - inspect: {asset: riser}\n";
  EXPECT_EQ(run("--mission " + p("asset.yaml") + " --out " + p("gt.tum")), 2);
  EXPECT_NE(err_.find("no asset 'riser'"), std::string::npos) << err_;

  std::ofstream(dir_ / "noscene.yaml") << "scene: nowhere.yaml\nstart: {x: 0, y: 0}\nlegs: [return]\n";
  EXPECT_EQ(run("--mission " + p("noscene.yaml") + " --out " + p("gt.tum")), 2);
  EXPECT_NE(err_.find("nowhere.yaml"), std::string::npos) << err_;

  EXPECT_EQ(run("--mission scenes/mission1.yaml --out " + p("gt.json")), 2);
  EXPECT_NE(err_.find("unknown trajectory format '.json'"), std::string::npos) << err_;
  EXPECT_EQ(run("--mission scenes/mission1.yaml --out " + p("gt.tum") + " --plot " + p("missing/map.png")), 2);
  EXPECT_NE(err_.find("does not exist"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "gt.tum"));
  EXPECT_FALSE(fs::exists(dir_ / "gt.json"));

  // --dr naming --out's file by another path, or through a link, is refused (the dead reckoning
  // was written over the ground truth).
  fs::create_directories(dir_ / "w");
  EXPECT_EQ(run("--mission scenes/mission1.yaml --out " + p("gt.tum") + " --dr " + p("w/../gt.tum")), 2);
  EXPECT_NE(err_.find("the same file as --out"), std::string::npos) << err_;
  std::ofstream(dir_ / "gt.tum") << "old\n";
  fs::create_symlink(dir_ / "gt.tum", dir_ / "dr.tum");
  EXPECT_EQ(run("--mission scenes/mission1.yaml --out " + p("gt.tum") + " --dr " + p("dr.tum")), 2);
  EXPECT_NE(err_.find("the same file as --out"), std::string::npos) << err_;
  EXPECT_EQ(readFile(dir_ / "gt.tum"), "old\n");
}

}  // namespace
