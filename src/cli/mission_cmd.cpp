// `flsim mission`: one closed-loop run (render -> perceive -> filter) of a mission file, with its
// trajectories, per-frame records, metrics and plots; and the filter and mission sections of
// `flsim bench`.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "flsim/mission/mission_benchmark.h"
#include "flsim/mission/mission_report.h"
#include "flsim/mission/mission_run.h"
#include "flsim/scene/scene.h"
#include "flsim/util/error.h"
#include "flsim/util/image_io.h"
#include "flsim/util/staged_output.h"

namespace fs = std::filesystem;

namespace flsim::cli {
namespace {

struct MissionArgs {
  std::string mission, out, config, sonar, mode, obs;
  long particles{kNotGiven};
  long seed{kNotGiven};
  bool frames{false};
};

void runMissionCommand(const MissionArgs& a) {
  // Everything that can fail on input is checked before any output exists.
  MissionOptions options = a.config.empty() ? MissionOptions{} : loadRunConfig(a.config);
  if (!a.mode.empty()) options.mode = parseRunMode(a.mode, "--mode");
  if (!a.obs.empty()) options.observations = parseObservationSet(a.obs, "--obs");
  if (a.particles != kNotGiven) {
    require(a.particles >= 1 && a.particles <= 10'000'000,
            "--particles: must be in [1, 10000000], got " + std::to_string(a.particles));
    options.particles = size_t(a.particles);
  }
  if (a.seed != kNotGiven) options.seed = uint64_t(a.seed);
  options.validate("run");
  const std::unique_ptr<MissionSetup> setup = loadMissionSetup(a.mission, a.sonar);

  StagedOutput out(a.out);
  out.requirePlaceable(missionOutputNames());
  FrameCallback on_frame;
  if (a.frames)
    on_frame = [&](const FrameView& v) {
      char name[64];
      std::snprintf(name, sizeof name, "frames/frame_%06zu.png", v.step.frame);
      writeFileAtomic(out.path(name), encodePng(frameOverlay(*setup, v)));
    };
  const MissionResult result = runMission(*setup, options, on_frame);
  writeMissionOutputs(*setup, result, out);
  out.commit();

  const MissionMetrics& m = result.metrics;
  std::printf("flsim mission: %s, %s, %s, N = %zu, seed %llu: %zu frames (%zu rendered), %.1f s, %.1f m\n",
              result.mission_name.c_str(), runModeName(options.mode), observationSetName(options.observations),
              result.particles, static_cast<unsigned long long>(options.seed), m.frames, m.frames_rendered,
              m.duration_s, m.distance_m);
  std::printf("  final error %.3f m, %.2f deg; mean %.3f m (dead reckoning final %.3f m)\n", m.final_position_error_m,
              radToDeg(m.final_yaw_error_rad), m.mean_position_error_m, m.dr_final_position_error_m);
  if (m.converged)
    std::printf("  converged (< %.2g m, < %.3g deg) from %.1f m travelled; mean error after %.3f m\n",
                options.converged_error_m, radToDeg(options.converged_yaw_rad), m.convergence_distance_m,
                m.mean_position_error_after_convergence_m);
  else
    std::printf("  did not converge (< %.2g m, < %.3g deg to the end)\n", options.converged_error_m,
                radToDeg(options.converged_yaw_rad));
  std::printf("  %.2f s wall (render %.2f, perception %.2f, filter %.3f, estimate %.3f): %.1fx real time\n",
              m.wall_time_s, m.render_time_s, m.perception_time_s, m.filter_time_s, m.estimate_time_s,
              m.mission_realtime_factor);
  std::printf("  wrote %s\n", out.destination().string().c_str());
}

void addMissionCommand(CLI::App& app) {
  auto a = std::make_shared<MissionArgs>();
  CLI::App* cmd =
      app.add_subcommand("mission", "run a closed-loop mission: render, perceive, localize with the particle filter");
  cmd->add_option("--mission", a->mission, "mission YAML file")->required();
  cmd->add_option("--out", a->out, "output directory (written all-or-nothing)")->required();
  cmd->add_option("--mode", a->mode,
                  "localization (100 m disc, any yaw) or tracking (1 m disc, +-9 deg); default tracking");
  cmd->add_option("--obs", a->obs, "observation models: sad or sad+prec (default)");
  cmd->add_option("--particles", a->particles, "particle count (default 3000 localization, 1500 tracking)");
  addSeedOption(cmd, a->seed, "seed of INS errors, filter, perception and speckle (default 1)");
  cmd->add_flag("--frames", a->frames, "also write every fan image with the detections drawn (frames/)");
  cmd->add_option("--config", a->config, "run config YAML (filter, perception, init; flags override it)");
  cmd->add_option("--sonar", a->sonar, "sonar YAML file (default: Tritech Gemini 720i)");
  cmd->callback([a] { runMissionCommand(*a); });
}
const CommandRegistrar kRegistrar{50, addMissionCommand};

// `flsim bench` filter section: one update (predict + SAD + PRec + resample) of 3000 particles
// against a bare loop of the 3000 projectObb calls one SAD detection implies.
void pfBench(const BenchContext& ctx, nlohmann::json& report) {
  const Scene scene = loadScene(ctx.scene_path);
  const PfBenchResult r = benchmarkPfOnScene(scene, SonarConfig{}, 3000, std::max(50, ctx.frames), ctx.rounds);
  report["pf_particles"] = r.particles;
  report["pf_bench_detections"] = r.detections;
  report["pf_update_us"] = r.update_us;
  report["pf_projectobb_only_us"] = r.projectobb_only_us;
  report["pf_update_to_projectobb_ratio"] = r.update_us / r.projectobb_only_us;
}
const BenchRegistrar kPfBench{40, "pf", pfBench};

// `flsim bench` mission section: a whole tracking run of the scene's mission1.yaml (if it has
// one beside it), rendering included, against mission time.
void missionBench(const BenchContext& ctx, nlohmann::json& report) {
  const fs::path mission = fs::path(ctx.scene_path).parent_path() / "mission1.yaml";
  std::error_code ec;
  if (!fs::exists(mission, ec)) {
    report["mission_bench"] = "skipped: no " + mission.string();
    return;
  }
  const std::unique_ptr<MissionSetup> setup = loadMissionSetup(mission.string());
  MissionOptions options;
  options.particle_snapshots = 0;
  const MissionResult r = runMission(*setup, options);
  const MissionMetrics& m = r.metrics;
  report["mission_bench"] = mission.string() + " (tracking, sad+prec, 1500 particles)";
  report["mission_frames"] = m.frames;
  report["mission_duration_s"] = m.duration_s;
  report["mission_wall_s"] = m.wall_time_s;
  report["mission_render_share"] = m.render_time_s / m.wall_time_s;
  report["mission_render_fps"] = double(m.frames_rendered) / m.render_time_s;
  report["mission_realtime_factor"] = m.mission_realtime_factor;
}
const BenchRegistrar kMissionBench{50, "mission", missionBench};

}  // namespace
}  // namespace flsim::cli
