// What a run writes: steps.csv, metrics.json, TUM files, plots, frame overlays.
#include "flsim/mission/mission_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/read_file.h"
#include "flsim/nav/trajectory_io.h"
#include "flsim/util/image_io.h"
#include "mission_test_util.h"

namespace fs = std::filesystem;

namespace flsim {
namespace {

using flsim::testing::readFile;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

class MissionReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setup_ = testing::tinyMission().release();
    MissionOptions o;
    o.particles = 400;
    result_ = new MissionResult(runMission(*setup_, o, [](const FrameView& v) {
      if (!overlay_ && v.step.true_detections > 0) overlay_ = new cv::Mat(frameOverlay(*setup_, v));
    }));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete overlay_;
    delete setup_;
  }
  static MissionSetup* setup_;
  static MissionResult* result_;
  static cv::Mat* overlay_;
};
MissionSetup* MissionReport::setup_ = nullptr;
MissionResult* MissionReport::result_ = nullptr;
cv::Mat* MissionReport::overlay_ = nullptr;

TEST_F(MissionReport, StepsCsvHasOneRowPerFrameAndNamedColumns) {
  const std::vector<std::string> lines = split(stepsCsv(*result_), '\n');
  ASSERT_EQ(lines.size(), result_->steps.size() + 1);
  const std::vector<std::string> header = split(lines[0], ',');
  EXPECT_EQ(header.size(), 29u);
  EXPECT_EQ(header[0], "frame");
  EXPECT_EQ(header[2], "distance_m");
  EXPECT_EQ(header[12], "position_error_m");
  for (size_t i = 1; i < lines.size(); ++i) ASSERT_EQ(split(lines[i], ',').size(), header.size()) << lines[i];
  // Row 100 carries step 100's numbers.
  const std::vector<std::string> row = split(lines[101], ',');
  const StepRecord& s = result_->steps[100];
  EXPECT_EQ(std::stoul(row[0]), 100u);
  EXPECT_NEAR(std::stod(row[1]), s.t_s, 1e-3);
  EXPECT_NEAR(std::stod(row[12]), s.position_error_m, 1e-4);
  EXPECT_EQ(std::stoi(row[22]), s.detections);
}

TEST_F(MissionReport, MetricsJsonNamesTheRunAndItsFigures) {
  const nlohmann::json j = metricsJson(*setup_, *result_);
  EXPECT_EQ(j["mission"], "tiny");
  EXPECT_EQ(j["mode"], "tracking");
  EXPECT_EQ(j["observations"], "sad+prec");
  EXPECT_EQ(j["particles"], 400);
  EXPECT_EQ(j["frames"], result_->steps.size());
  EXPECT_DOUBLE_EQ(j["final_position_error_m"].get<double>(), result_->metrics.final_position_error_m);
  EXPECT_TRUE(j["convergence"].contains("definition"));
  EXPECT_EQ(j["convergence"]["converged"], result_->metrics.converged);
  EXPECT_GT(j["mission_realtime_factor"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["pf"]["sad"]["eta"].get<double>(), result_->options.pf.sad.eta);
  EXPECT_DOUBLE_EQ(j["pf"]["orbit"]["fraction"].get<double>(), 0.0);
  EXPECT_TRUE(j["sonar"].is_object());
  EXPECT_TRUE(j["timing"].contains("render_time_s"));
}

TEST_F(MissionReport, WritesEveryFileAtomically) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("flsim_mission_report_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  {
    StagedOutput out(dir);
    writeMissionOutputs(*setup_, *result_, out);
    EXPECT_FALSE(fs::exists(dir / "steps.csv"));  // nothing visible before commit
    out.commit();
  }
  for (const char* f : {"gt.tum", "est.tum", "dr.tum", "steps.csv", "metrics.json", "map.png", "errors.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // missionOutputNames() (what `flsim mission` checks it can place before running) lists them all.
  std::set<std::string> written, named;
  for (const auto& e : fs::directory_iterator(dir)) written.insert(e.path().filename().string());
  for (const std::string& n : missionOutputNames()) named.insert(n);
  EXPECT_EQ(written, named);
  EXPECT_EQ(readPoseFile(dir / "gt.tum").size(), result_->truth.size());
  EXPECT_EQ(readPoseFile(dir / "dr.tum").size(), result_->dead_reckoning.size());
  const std::vector<StampedPose> est = readPoseFile(dir / "est.tum");
  ASSERT_EQ(est.size(), result_->steps.size());
  EXPECT_NEAR(est.back().pose.x, result_->steps.back().estimate.x, 1e-5);
  const cv::Mat map = readImage(dir / "map.png"), errors = readImage(dir / "errors.png");
  EXPECT_EQ(map.cols, 1100);
  EXPECT_EQ(map.rows, 900);
  EXPECT_EQ(errors.cols, 1100);
  EXPECT_EQ(errors.rows, 850);
  EXPECT_NO_THROW(nlohmann::json::parse(readFile(dir / "metrics.json")));
  fs::remove_all(dir);
}

TEST_F(MissionReport, FrameOverlayDrawsOnTheFan) {
  ASSERT_NE(overlay_, nullptr);
  EXPECT_EQ(overlay_->type(), CV_8UC3);
  EXPECT_EQ(overlay_->cols, setup_->sonar().image_width_px);
  EXPECT_EQ(overlay_->rows, setup_->sonar().image_height_px);
  // Coloured pixels exist (boxes, text), where the grey fan alone has none.
  int coloured = 0;
  for (int v = 0; v < overlay_->rows; ++v)
    for (int u = 0; u < overlay_->cols; ++u) {
      const cv::Vec3b p = overlay_->at<cv::Vec3b>(v, u);
      coloured += p[0] != p[1] || p[1] != p[2];
    }
  EXPECT_GT(coloured, 100);
}

TEST_F(MissionReport, MapShowsEveryLayer) {
  const Plot plot = missionMapPlot(*setup_, *result_);
  EXPECT_TRUE(plot.equal_aspect);
  EXPECT_EQ(plot.polygons.size(), setup_->scene().assets.size());
  int clouds = 0;
  for (const ScatterSeries& s : plot.scatters) clouds += s.label.rfind("particles at", 0) == 0;
  EXPECT_EQ(clouds, int(result_->snapshots.size()));
  EXPECT_EQ(result_->snapshots.size(), 6u);
  bool has_estimate = false, has_dr = false;
  for (const LineSeries& l : plot.lines) {
    has_estimate |= l.label.find("estimate") != std::string::npos;
    has_dr |= l.label == "dead reckoning";
  }
  EXPECT_TRUE(has_estimate);
  EXPECT_TRUE(has_dr);
}

}  // namespace
}  // namespace flsim
