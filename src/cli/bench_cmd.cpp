// `flsim bench`: speed figures as ratios against a baseline measured in the same run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "flsim/scene/ray_scene.h"
#include "flsim/sonar/renderer.h"
#include "flsim/sonar/sonar_config_yaml.h"
#include "flsim/util/error.h"
#include "flsim/util/hash.h"
#include "flsim/util/staged_output.h"

namespace flsim::cli {
namespace {

struct BenchArgs {
  BenchContext ctx;
  std::string json;
  std::vector<std::string> only;  // sections to run (all if empty)
};

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// FNV-1a over the bytes of an array, continuing from `h`.
template <typename T>
uint64_t digest(const AlignedVector<T>& v, uint64_t h) {
  return fnv1a64(v.data(), v.size() * sizeof(T), h);
}

// CPU time of every thread of the process so far [s].
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The value at fraction q of the sorted values (q = 0.5: the median, the upper one of an even count).
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size())))];
}

double median(const std::vector<double>& v) {
  return quantile(v, 0.5);
}

// Viewpoints circling the first asset at 6-14 m, at 4 m altitude, facing it.
std::vector<Isometry3> benchPoses(const Scene& scene, const SonarConfig& config) {
  Vector3 c(0, 0, scene.seabedZ());
  if (!scene.assets.empty()) c = scene.assets[0].pose().translation();
  std::vector<Isometry3> poses;
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * kPi * i / 16, d = 6.0 + 8.0 * (i % 4) / 3.0;
    Pose3 p;
    p.x = c.x() - d * std::cos(a);
    p.y = c.y() - d * std::sin(a);
    p.z = scene.seabedZ() + 4.0;
    p.yaw = a;
    poses.push_back(p.toIsometry() * config.mountPose());
  }
  return poses;
}

// The renderer section: bare Embree casting of a frame's rays (the baseline) against the full
// frame, interleaved in rounds so drift affects both alike; medians are reported.
void renderBench(const BenchContext& ctx, nlohmann::json& report) {
  const Scene scene = loadScene(ctx.scene_path);
  const SonarConfig config;
  const RayScene rays(scene);
  const SonarRenderer renderer(rays, config, scene.description.water, -scene.seabedZ());
  const auto poses = benchPoses(scene, config);
  // The frame as render() forms it, and with the range maps as well (on request).
  SonarFrame frame, ranged;
  ranged.with_ranges = true;
  long sink = 0;
  for (int i = 0; i < 20; ++i) {  // warm-up: page in tables, spin up the thread pool
    sink += renderer.castOnly(poses[size_t(i) % poses.size()]);
    renderer.render(poses[size_t(i) % poses.size()], 1, uint64_t(i), frame);
    renderer.render(poses[size_t(i) % poses.size()], 1, uint64_t(i), ranged);
  }
  std::vector<double> cast_s, render_s, cpu_ratio, with_range_ratio;
  std::vector<SonarRenderer::StageTimes> stages;
  for (int r = 0; r < ctx.rounds; ++r) {
    const double c0 = processCpuSeconds();
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < ctx.frames; ++i) sink += renderer.castOnly(poses[size_t(i) % poses.size()]);
    auto t1 = std::chrono::steady_clock::now();
    const double c1 = processCpuSeconds();
    SonarRenderer::StageTimes round;
    for (int i = 0; i < ctx.frames; ++i)
      renderer.render(poses[size_t(i) % poses.size()], 1, uint64_t(i), frame, &round);
    auto t2 = std::chrono::steady_clock::now();
    const double c2 = processCpuSeconds();
    for (int i = 0; i < ctx.frames; ++i) renderer.render(poses[size_t(i) % poses.size()], 1, uint64_t(i), ranged);
    auto t3 = std::chrono::steady_clock::now();
    with_range_ratio.push_back(seconds(t2, t3) / seconds(t0, t1));
    cast_s.push_back(seconds(t0, t1) / ctx.frames);
    render_s.push_back(seconds(t1, t2) / ctx.frames);
    cpu_ratio.push_back((c2 - c1) / (c1 - c0));
    stages.push_back(round);
  }
  // The ratio is taken within each round, where the two were timed back to back: the host's
  // speed drifts between rounds (by 20 % and more on shared machines), and a ratio of medians
  // taken from different rounds would mix its phases.
  std::vector<double> ratio;
  for (size_t r = 0; r < render_s.size(); ++r) ratio.push_back(render_s[r] / cast_s[r]);
  const double cast = median(cast_s), full = median(render_s);
  // Where the frame's time goes, in the round whose frame time is the median.
  const size_t mid = size_t(std::find(render_s.begin(), render_s.end(), full) - render_s.begin());
  report["render_form_us"] = stages[mid].form_s / ctx.frames * 1e6;
  report["render_leak_us"] = stages[mid].leak_s / ctx.frames * 1e6;
  report["render_gather_us"] = stages[mid].gather_s / ctx.frames * 1e6;
  const double rays_per_frame = double(config.raysPerFrame());
  report["rays_per_frame"] = rays_per_frame;
  report["bare_raycast_fps"] = 1.0 / cast;
  report["render_fps"] = 1.0 / full;
  report["render_to_raycast_time_ratio"] = median(ratio);
  // Its spread over the rounds (the first and third quartiles): how much the host moved it.
  report["render_to_raycast_time_ratio_q1"] = quantile(ratio, 0.25);
  report["render_to_raycast_time_ratio_q3"] = quantile(ratio, 0.75);
  // The same in CPU time (all threads): what the frame costs whatever else the host runs. Time
  // the host gives to other guests or processes counts to the wall ratio, not to this one.
  report["render_to_raycast_cpu_ratio"] = median(cpu_ratio);
  report["render_with_ranges_to_raycast_time_ratio"] = median(with_range_ratio);
  report["mrays_per_s"] = rays_per_frame / cast * 1e-6;
  report["raycast_hits_checksum"] = sink;
  // What the frames hold: a digest of every output array of one frame at each pose (seed 1,
  // frame index = pose), the same whatever --frames and --rounds. Equal digests mean equal bits:
  // a change that should not alter the images can be checked to leave it alone.
  uint64_t h = kFnv1aBasis;
  for (size_t i = 0; i < poses.size(); ++i) {
    renderer.render(poses[i], 1, uint64_t(i), ranged);
    h = digest(ranged.polar, h), h = digest(ranged.polar_u8, h), h = digest(ranged.polar_instance, h);
    h = digest(ranged.polar_range, h), h = digest(ranged.fan, h), h = digest(ranged.fan_instance, h);
    h = digest(ranged.fan_range, h);
  }
  report["render_output_digest"] = hex64(h);
  // The same of the frame as render() forms it without the range maps (what the datasets and
  // missions get), whose other arrays must be those of the frame with them.
  uint64_t d = kFnv1aBasis;
  for (size_t i = 0; i < poses.size(); ++i) {
    renderer.render(poses[i], 1, uint64_t(i), frame);
    d = digest(frame.polar, d), d = digest(frame.polar_u8, d), d = digest(frame.polar_instance, d);
    d = digest(frame.fan, d), d = digest(frame.fan_instance, d);
  }
  report["render_default_frame_digest"] = hex64(d);
}
const BenchRegistrar kRenderBench{10, "render", renderBench};

void addBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  a->ctx.scene_path = "scenes/plant.yaml";
  CLI::App* cmd = app.add_subcommand("bench", "measure speed against in-run baselines (render, dataset, filter, ...)");
  cmd->add_option("--scene", a->ctx.scene_path, "scene YAML file");
  cmd->add_option("--json", a->json, "write the figures to this JSON file");
  cmd->add_option("--frames", a->ctx.frames, "work items per round")->check(CLI::Range(1, 100000));
  cmd->add_option("--rounds", a->ctx.rounds, "rounds (the median is reported)")->check(CLI::Range(1, 100));
  std::string names;
  for (const std::string& name : registeredBenchNames()) names += (names.empty() ? "" : ", ") + name;
  cmd->add_option("--only", a->only, "run only these sections (" + names + ")")->delimiter(',');
  cmd->callback([a] {
    const std::vector<std::string> known = registeredBenchNames();
    for (const std::string& name : a->only)
      require(std::find(known.begin(), known.end(), name) != known.end(),
              "--only: no bench section named '" + name + "'");
    if (!a->json.empty()) checkDestination(a->json, "--json");
    nlohmann::json report = {{"scene", a->ctx.scene_path}};
    runRegisteredBenches(a->ctx, report, a->only);
    for (const auto& [key, value] : report.items())
      if (value.is_number_float())
        std::printf("%-32s %.3f\n", key.c_str(), value.get<double>());
      else
        std::printf("%-32s %s\n", key.c_str(), value.dump().c_str());
    if (!a->json.empty()) writeFileAtomic(a->json, report.dump(2) + "\n");
  });
}
const CommandRegistrar kRegistrar{90, addBenchCommand};

}  // namespace
}  // namespace flsim::cli
