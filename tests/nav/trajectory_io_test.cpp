// Trajectory files: TUM as evo reads it, CSV with a header, format by extension, atomic writes,
// clear errors on bad files.
#include "flsim/nav/trajectory_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/read_file.h"
#include "flsim/util/error.h"
#include "nav_test_util.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

using flsim::testing::readFile;

class TrajectoryIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("flsim_trajio_" + std::to_string(::getpid()) + "_" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::vector<StampedPose> samplePoses() {
  std::vector<StampedPose> p;
  // Yaws over several turns (continuous, beyond +-pi) and both signs.
  for (int i = 0; i < 50; ++i)
    p.push_back({0.05 * i, Pose2{1.5 * i - 20.0, -0.25 * i, -7.0 + 0.3 * i}, -27.0 + 0.01 * i});
  return p;
}

TEST_F(TrajectoryIo, TumHasEightFieldsAndAUnitYawQuaternion) {
  const std::vector<StampedPose> poses = samplePoses();
  std::istringstream in(formatTum(poses));
  std::string line;
  size_t n = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double v[8];
    for (double& x : v) ASSERT_TRUE(static_cast<bool>(ls >> x)) << line;
    std::string extra;
    EXPECT_FALSE(static_cast<bool>(ls >> extra)) << line;
    const StampedPose& p = poses[n];
    EXPECT_NEAR(v[0], p.t_s, 1e-6);
    EXPECT_NEAR(v[1], p.pose.x, 1e-6);
    EXPECT_NEAR(v[3], p.z, 1e-6);
    EXPECT_EQ(v[4], 0.0);
    EXPECT_EQ(v[5], 0.0);
    EXPECT_NEAR(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7], 1.0, 1e-8);
    // q = (0, 0, sin(yaw/2), cos(yaw/2)): 2 atan2(qz, qw) is the yaw modulo 2 pi.
    EXPECT_NEAR(wrapAngle(2.0 * std::atan2(v[6], v[7]) - p.pose.yaw), 0.0, 1e-8);
    ++n;
  }
  EXPECT_EQ(n, poses.size());
}

TEST_F(TrajectoryIo, RoundTripsTumAndCsv) {
  const std::vector<StampedPose> poses = samplePoses();
  for (const char* name : {"a.tum", "a.txt", "a.csv", "A.CSV"}) {
    const fs::path file = dir_ / name;
    writePoseFile(file, poses);
    const std::vector<StampedPose> back = readPoseFile(file);
    ASSERT_EQ(back.size(), poses.size()) << name;
    for (size_t i = 0; i < poses.size(); ++i) {
      EXPECT_NEAR(back[i].t_s, poses[i].t_s, 1e-6) << name;
      EXPECT_NEAR(back[i].pose.x, poses[i].pose.x, 1e-6) << name;
      EXPECT_NEAR(back[i].pose.y, poses[i].pose.y, 1e-6) << name;
      EXPECT_NEAR(back[i].z, poses[i].z, 1e-6) << name;
      EXPECT_NEAR(wrapAngle(back[i].pose.yaw - poses[i].pose.yaw), 0.0, 1e-8) << name;
    }
  }
  EXPECT_EQ(readFile(dir_ / "a.csv").substr(0, 24), "t_s,x_m,y_m,z_m,yaw_rad\n");
}

TEST_F(TrajectoryIo, GroundTruthCsvCarriesEveryField) {
  const Scene scene = test::makeTestScene();
  const Trajectory t = generateTrajectory(test::makeTestMission(), scene);
  const fs::path file = dir_ / "gt.csv";
  writeTrajectoryFile(file, t);
  std::istringstream in(readFile(file));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t_s,x_m,y_m,z_m,yaw_rad,surge_mps,sway_mps,yaw_rate_rad_s,distance_m,leg,phase");
  size_t rows = 0;
  bool saw_inspect = false;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 10) << line;
    saw_inspect = saw_inspect || line.find(",inspect") != std::string::npos;
  }
  EXPECT_EQ(rows, t.samples.size());
  EXPECT_TRUE(saw_inspect);
  // The pose columns read back (extra columns are ignored).
  const std::vector<StampedPose> back = readPoseFile(file);
  ASSERT_EQ(back.size(), t.samples.size());
  EXPECT_NEAR(back[rows / 2].pose.x, t.samples[rows / 2].pose.x, 1e-6);
  // TUM of the same trajectory has one line per sample.
  writeTrajectoryFile(dir_ / "gt.tum", t);
  EXPECT_EQ(readPoseFile(dir_ / "gt.tum").size(), t.samples.size());
}

TEST_F(TrajectoryIo, FormatFollowsTheExtension) {
  EXPECT_EQ(trajectoryFormatFor("x.tum"), TrajectoryFormat::kTum);
  EXPECT_EQ(trajectoryFormatFor("dir/x.TXT"), TrajectoryFormat::kTum);
  EXPECT_EQ(trajectoryFormatFor("x.csv"), TrajectoryFormat::kCsv);
  try {
    trajectoryFormatFor("out/x.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out/x.json: unknown trajectory format '.json'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(writePoseFile(dir_ / "x", samplePoses()), Error);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

TEST_F(TrajectoryIo, UnwritablePathFailsAndLeavesNothing) {
  const fs::path bad = dir_ / "missing" / "dir" / "gt.tum";
  try {
    writePoseFile(bad, samplePoses());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(bad));
  // Only the files written on purpose are in the folder (no temporaries left).
  writePoseFile(dir_ / "ok.tum", samplePoses());
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1u);
}

TEST_F(TrajectoryIo, BadFilesNameTheLine) {
  std::ofstream(dir_ / "bad.tum") << "# comment\n0 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 0\n";
  try {
    readPoseFile(dir_ / "bad.tum");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum: line 3: expected 8 fields"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ / "q.tum") << "0 1 2 3 0 0 0.5 0.5\n";
  EXPECT_THROW(readPoseFile(dir_ / "q.tum"), Error);  // not a unit quaternion
  std::ofstream(dir_ / "nan.tum") << "0 nan 2 3 0 0 0 1\n";
  EXPECT_THROW(readPoseFile(dir_ / "nan.tum"), Error);
  std::ofstream(dir_ / "hdr.csv") << "t,x,y\n0,1,2\n";
  try {
    readPoseFile(dir_ / "hdr.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hdr.csv: line 1: CSV header lacks column 't_s'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(readPoseFile(dir_ / "absent.tum"), Error);
}

}  // namespace
}  // namespace flsim
