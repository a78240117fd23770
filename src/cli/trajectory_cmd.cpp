// `flsim trajectory`: a mission's ground truth (and optionally dead reckoning) as TUM or CSV,
// and a top-down map of it.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "flsim/nav/dead_reckoning.h"
#include "flsim/nav/ins_model.h"
#include "flsim/nav/mission.h"
#include "flsim/nav/plot.h"
#include "flsim/nav/trajectory.h"
#include "flsim/nav/trajectory_io.h"
#include "flsim/scene/scene.h"
#include "flsim/util/error.h"
#include "flsim/util/image_io.h"
#include "flsim/util/staged_output.h"

namespace fs = std::filesystem;

namespace flsim::cli {
namespace {

struct TrajectoryArgs {
  std::string mission, out, dr, plot;
  uint64_t seed{1};
};

// Whether two paths name one file: the same after making them absolute and resolving symbolic
// links ("gt.tum" and "./w/../gt.tum", or a link to the other).
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  const fs::path pa = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path pb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return pa == pb;
}

void runTrajectory(const TrajectoryArgs& a) {
  // Everything that can fail on input is checked before any output exists.
  trajectoryFormatFor(a.out);
  checkDestination(a.out, "--out");
  if (!a.dr.empty()) {
    trajectoryFormatFor(a.dr);
    checkDestination(a.dr, "--dr");
    require(!sameFile(a.dr, a.out), "--dr: " + a.dr + ": the same file as --out " + a.out);
  }
  if (!a.plot.empty()) {
    require(fs::path(a.plot).extension() == ".png", "--plot: " + a.plot + ": expected a .png file");
    checkDestination(a.plot, "--plot");
  }
  const Mission mission = loadMission(a.mission);
  const Scene scene = loadScene(mission.scene_path);
  const Trajectory truth = generateTrajectory(mission, scene);
  std::vector<StampedPose> dr;
  DriftStats drift;
  if (!a.dr.empty() || !a.plot.empty()) {
    const std::vector<InsSample> ins = simulateIns(truth, mission.ins, a.seed, scene.seabedZ());
    dr = deadReckon(mission.start, ins);
    drift = measureDrift(truth, dr);
  }
  const std::vector<StampedPose> gt = toStampedPoses(truth);
  cv::Mat map;
  if (!a.plot.empty()) {
    const std::string title =
        fs::path(a.mission).stem().string() + ": ground truth" +
        (a.dr.empty() ? std::string() : " and dead reckoning (seed " + std::to_string(a.seed) + ")");
    map = renderPlot(trajectoryMapPlot(scene, gt, a.dr.empty() ? nullptr : &dr, title));
  }

  // All or nothing: on a failure every destination is as it was (a file replaced is put back).
  std::vector<std::pair<fs::path, std::string>> files;
  files.emplace_back(a.out, trajectoryFileBytes(a.out, truth));
  if (!a.dr.empty()) files.emplace_back(a.dr, poseFileBytes(a.dr, dr));
  if (!a.plot.empty()) files.emplace_back(a.plot, encodePng(map, PngOptions{6, false}));
  writeFilesAtomic(files);

  double max_speed = 0.0, max_rate = 0.0;
  for (const TrajectorySample& s : truth.samples) {
    max_speed = std::max(max_speed, s.velocity_body_mps.norm());
    max_rate = std::max(max_rate, std::abs(s.yaw_rate_rad_s));
  }
  std::printf(
      "flsim trajectory: %s: %zu samples at %.6g Hz, %.1f s, %.1f m, max speed %.3f m/s, max yaw rate %.2f deg/s\n",
      a.mission.c_str(), truth.samples.size(), mission.ins_rate_hz, truth.duration(), truth.distance(), max_speed,
      radToDeg(max_rate));
  std::printf("  wrote %s", a.out.c_str());
  if (!a.dr.empty()) std::printf(", %s", a.dr.c_str());
  if (!a.plot.empty()) std::printf(", %s", a.plot.c_str());
  std::printf("\n");
  if (!dr.empty())
    std::printf(
        "  dead reckoning (seed %llu): max error %.3f m (%.2f %% of distance), final error %.3f m, max yaw error %.3f "
        "deg\n",
        static_cast<unsigned long long>(a.seed), drift.max_error_m, drift.max_error_percent, drift.final_error_m,
        radToDeg(drift.max_yaw_error_rad));
}

void addTrajectoryCommand(CLI::App& app) {
  auto args = std::make_shared<TrajectoryArgs>();
  CLI::App* cmd = app.add_subcommand("trajectory", "generate a mission's ground-truth trajectory (and dead reckoning)");
  cmd->add_option("--mission", args->mission, "mission YAML file")->required();
  cmd->add_option("--out", args->out, "ground truth: .tum/.txt (TUM, for evo) or .csv (every field)")->required();
  cmd->add_option("--dr", args->dr, "also write the INS/DVL dead reckoning (.tum/.txt or .csv)");
  addSeedOption(cmd, args->seed, "seed of the INS/DVL errors");
  cmd->add_option("--plot", args->plot, "top-down map PNG (assets, ground truth, dead reckoning with --dr)");
  cmd->callback([args] { runTrajectory(*args); });
}
const CommandRegistrar kRegistrar{40, addTrajectoryCommand};

}  // namespace
}  // namespace flsim::cli
