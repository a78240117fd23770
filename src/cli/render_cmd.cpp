#include <cmath>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "flsim/scene/ray_scene.h"
#include "flsim/sonar/frame_io.h"
#include "flsim/sonar/sonar_config_yaml.h"
#include "flsim/util/error.h"
#include "flsim/util/staged_output.h"

namespace flsim::cli {

Pose3 parsePoseFlag(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0')
      throw Error(flag + ": '" + item + "' is not a number (expected x,y,z,yaw_deg)");
    if (!std::isfinite(x)) throw Error(flag + ": value " + std::to_string(v.size() + 1) + " is not finite: " + item);
    v.push_back(x);
  }
  if ((v.size() != 4 && v.size() != 6) || text.back() == ',')
    throw Error(flag + ": expected x,y,z,yaw_deg or x,y,z,yaw_deg,roll_deg,pitch_deg, got '" + text + "'");
  Pose3 p;
  p.x = v[0], p.y = v[1], p.z = v[2], p.yaw = degToRad(v[3]);
  if (v.size() == 6) p.roll = degToRad(v[4]), p.pitch = degToRad(v[5]);
  return p;
}

namespace {

struct RenderArgs {
  std::string scene, sonar, pose, out;
  uint64_t seed{1};
};

void runRender(const RenderArgs& a) {
  // Everything that can fail on input is checked before any output exists.
  const Pose3 vehicle = parsePoseFlag(a.pose, "--pose");
  const Scene scene = loadScene(a.scene);
  const SonarConfig config = a.sonar.empty() ? SonarConfig{} : loadSonarConfig(a.sonar);
  const RayScene rays(scene);
  const Isometry3 X_MB = vehicle.toIsometry();
  const Isometry3 X_MS = X_MB * config.mountPose();
  const SonarRenderer renderer(rays, config, scene.description.water, -X_MS.translation().z());

  StagedOutput out(a.out);
  SonarFrame frame;
  frame.with_ranges = true;
  renderer.render(X_MS, a.seed, 0, frame);
  writeFrameFiles(frame, out);
  const nlohmann::json meta = frameJson(scene, renderer, frame, X_MB, X_MS, a.seed);
  writeFileAtomic(out.path("frame.json"), meta.dump(2) + "\n");
  out.commit();

  std::cout << "flsim render: wrote " << out.destination().string() << " (" << frame.beams << " beams x " << frame.bins
            << " bins, fan " << frame.width << " x " << frame.height << ")\n";
  for (const auto& asset : meta["assets"])
    if (asset["visible_pixels"].get<long>() > 0)
      std::cout << "  " << asset["name"].get<std::string>() << ": " << asset["visible_pixels"] << " px\n";
}

}  // namespace

namespace {
void addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "render one sonar frame of a scene from a vehicle pose");
  cmd->add_option("--scene", args->scene, "scene YAML file")->required();
  cmd->add_option("--pose", args->pose, "vehicle pose in the map frame: x,y,z,yaw_deg[,roll_deg,pitch_deg]")
      ->required();
  cmd->add_option("--out", args->out, "output directory")->required();
  cmd->add_option("--sonar", args->sonar, "sonar YAML file (default: Tritech Gemini 720i)");
  addSeedOption(cmd, args->seed, "seed of speckle and noise");
  cmd->callback([args] { runRender(*args); });
}
const CommandRegistrar kRegistrar{10, addRenderCommand};
}  // namespace

}  // namespace flsim::cli
