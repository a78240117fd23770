// `flsim dataset` and `flsim dataset merge`: thin wrappers over flsim/dataset; plus the dataset
// section of `flsim bench`.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "flsim/dataset/dataset_generator.h"
#include "flsim/dataset/png_encoder.h"
#include "flsim/dataset/progress.h"
#include "flsim/sonar/frame_io.h"
#include "flsim/sonar/sonar_config_yaml.h"
#include "flsim/util/error.h"

namespace fs = std::filesystem;

namespace flsim::cli {
namespace {

struct DatasetArgs {
  std::string config, out, obb_source, shard;
  uint64_t seed{0};
  int previews{0};
  bool dota{false}, resume{false};
  CLI::Option *seed_opt{nullptr}, *previews_opt{nullptr}, *dota_opt{nullptr};
};

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

void printSummary(const RunSummary& s, double seconds, long rendered) {
  const nlohmann::json& c = s.manifest.at("counts");
  std::printf("  images: train %ld, val %ld, test %ld (none: %ld / %ld / %ld)\n", c["images"]["train"].get<long>(),
              c["images"]["val"].get<long>(), c["images"]["test"].get<long>(), c["none_images"]["train"].get<long>(),
              c["none_images"]["val"].get<long>(), c["none_images"]["test"].get<long>());
  std::printf("  objects per class (train / val / test):\n");
  for (const auto& [name, n] : c["objects"]["train"].items())
    std::printf("    %-20s %6ld %6ld %6ld\n", name.c_str(), n.get<long>(), c["objects"]["val"][name].get<long>(),
                c["objects"]["test"][name].get<long>());
  const auto& iou = s.manifest.at("obb_iou_pose_vs_pixels");
  if (!iou["mean"].is_null())
    std::printf("  mean IoU of pose and pixel OBBs: %.3f over %ld objects\n", iou["mean"].get<double>(),
                iou["objects"].get<long>());
  const auto& dropped = c["dropped_views"];
  if (dropped.contains("no_visible_asset"))
    std::printf("  dropped %ld views that see no asset\n", dropped["no_visible_asset"].get<long>());
  if (dropped.contains("visible_asset_unlabelled"))
    std::printf("  dropped %ld views where an asset has an echo but its box falls mostly outside the fan\n",
                dropped["visible_asset_unlabelled"].get<long>());
  for (const auto& [split, names] : s.manifest.at("classify_missing_classes").items())
    std::printf("  warning: classify/%s has no images of %zu region classes (%s...): their folders are empty\n",
                split.c_str(), names.size(), names[0].get<std::string>().c_str());
  if (rendered > 0)
    std::printf("  %ld images rendered in %.1f s (%.1f images/s)\n", rendered, seconds, double(rendered) / seconds);
}

void runDataset(const DatasetArgs& a) {
  DatasetConfig config = loadDatasetConfig(a.config);
  if (a.seed_opt->count()) config.seed = a.seed;
  if (!a.obb_source.empty()) config.labels.obb_source = parseObbSource(a.obb_source, "--obb-source");
  if (a.previews_opt->count()) config.output.previews = a.previews;
  if (a.dota_opt->count()) config.output.dota = a.dota;
  config.validate(a.config);
  const ShardSpec shard = a.shard.empty() ? ShardSpec{} : parseShard(a.shard);
  const Scene scene = loadScene(config.scene_path);
  const SonarConfig sonar = config.sonar_path.empty() ? SonarConfig{} : loadSonarConfig(config.sonar_path);
  const DatasetGenerator generator(scene, sonar, config);

  const PosePlan& plan = generator.plan();
  long discarded = 0;
  for (int r = 0; r < kNumDiscardReasons; ++r)
    discarded += plan.discarded_object[size_t(r)] + plan.discarded_none[size_t(r)];
  std::printf("flsim dataset: %zu images planned (%ld grid points; %ld poses discarded for collisions)%s\n",
              plan.poses.size(), plan.grid_points, discarded, shard.count > 1 ? (", shard " + a.shard).c_str() : "");
  std::fflush(stdout);

  std::unique_ptr<ProgressReporter> progress;
  RunOptions options;
  options.resume = a.resume;
  options.shard = shard;
  options.on_start = [&](long pending) {
    progress = std::make_unique<ProgressReporter>(stderr, "flsim dataset", pending);
  };
  options.on_progress = [&](long done, long) { progress->update(done); };
  const auto t0 = std::chrono::steady_clock::now();
  const RunSummary s = generator.run(a.out, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress->finish(s.rendered);
  std::printf("flsim dataset: wrote %s (%s: %ld of %ld images finished, %ld already there)\n",
              fs::absolute(a.out).lexically_normal().string().c_str(), s.complete ? "complete" : "incomplete",
              s.skipped + s.rendered, s.planned, s.skipped);
  printSummary(s, seconds, s.rendered);
}

void runMerge(const MergeArgs& a) {
  std::vector<fs::path> dirs(a.shards.begin(), a.shards.end());
  const RunSummary s = mergeDatasetShards(a.out, dirs);
  std::printf("flsim dataset merge: wrote %s from %zu shards (%ld images)\n",
              fs::absolute(a.out).lexically_normal().string().c_str(), dirs.size(), s.planned);
  printSummary(s, 0.0, 0);
}

void addDatasetCommand(CLI::App& app) {
  auto a = std::make_shared<DatasetArgs>();
  auto m = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "dataset", "render a labelled dataset (YOLO OBB detection + place-region classification) from pose grids");
  cmd->add_option("--config", a->config, "dataset YAML file (see scenes/dataset_plant.yaml)");
  cmd->add_option("--out", a->out, "output directory (must not exist or be empty, unless --resume)");
  a->seed_opt = addSeedOption(cmd, a->seed, "seed of poses' jitter, splits and rendering (overrides the config)");
  cmd->add_option("--obb-source", a->obb_source, "OBB written to the YOLO labels: pose (default) or pixels");
  a->previews_opt = cmd->add_option("--previews", a->previews, "write N preview images with the labels drawn")
                        ->check(CLI::Range(0, 100000));
  a->dota_opt = cmd->add_flag("--dota", a->dota, "also write DOTA labels (dota/<split>/labelTxt)");
  cmd->add_flag("--resume", a->resume, "continue an interrupted run in --out");
  cmd->add_option("--shard", a->shard, "write part i of N (0-based, i/N); join the parts with `flsim dataset merge`");

  CLI::App* merge = cmd->add_subcommand("merge", "join shard directories into one dataset, byte-identical to one run");
  merge->add_option("--out", m->out, "output directory (must not exist or be empty)")->required();
  merge->add_option("shards", m->shards, "shard directories written with --shard i/N")->required();
  merge->callback([m] { runMerge(*m); });

  cmd->callback([a, cmd, merge] {
    if (merge->parsed()) return;
    if (a->config.empty()) throw CLI::RequiredError("--config");
    if (a->out.empty()) throw CLI::RequiredError("--out");
    (void)cmd;
    runDataset(*a);
  });
}
const CommandRegistrar kRegistrar{30, addDatasetCommand};

// The dataset section of `flsim bench`: labelled images per second of the default dataset
// config (render, labels, PNG, writes), against rendering the same poses the same way (parallel
// over poses) without anything else, in the same run.
void datasetBench(const BenchContext& ctx, nlohmann::json& report) {
  const Scene scene = loadScene(ctx.scene_path);
  DatasetConfig config;
  config.scene_path = ctx.scene_path;
  const SonarConfig sonar;
  const DatasetGenerator generator(scene, sonar, config);
  const long n = std::min<long>(std::max(ctx.frames, 50) * 2, long(generator.plan().poses.size()));
  const fs::path dir = fs::temp_directory_path() / ("flsim-bench-dataset-" + std::to_string(::getpid()));
  std::error_code ec;
  long sink = generator.renderOnly(std::min<long>(n, 40));  // warm-up
  std::vector<double> render_s, dataset_s;
  RunOptions options;
  options.stop_after = n;
  for (int r = 0; r < ctx.rounds; ++r) {
    fs::remove_all(dir, ec);
    auto t0 = std::chrono::steady_clock::now();
    sink += generator.renderOnly(n);
    auto t1 = std::chrono::steady_clock::now();
    generator.run(dir, options);
    auto t2 = std::chrono::steady_clock::now();
    render_s.push_back(std::chrono::duration<double>(t1 - t0).count());
    dataset_s.push_back(std::chrono::duration<double>(t2 - t1).count());
  }
  fs::remove_all(dir, ec);
  std::sort(render_s.begin(), render_s.end());
  std::sort(dataset_s.begin(), dataset_s.end());
  const double render = render_s[render_s.size() / 2], dataset = dataset_s[dataset_s.size() / 2];

  // PNG encoding of one representative frame: the dataset's encoder (fixed Up filter) against
  // OpenCV's (libpng, adaptive filters) at the same zlib setting and at zlib's default level.
  SonarFrame frame;
  const Isometry3 X_MS = generator.plan().poses[size_t(n / 2)].vehicle.toIsometry() * sonar.mountPose();
  const RayScene rays(scene);
  const SonarRenderer renderer(rays, sonar, scene.description.water, -scene.seabedZ());
  renderer.render(X_MS, 1, 0, frame);
  const cv::Mat fan = fanImage(frame);
  auto encodeMs = [&](auto&& encode, size_t& bytes) {
    const int reps = 40;
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) bytes = encode().size();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
  };
  const PngOptions png = config.output.png;
  size_t fast_bytes = 0, cv_bytes = 0, zlib_bytes = 0;
  const double fast_ms = encodeMs(
      [&] { return encodeGrayPng(frame.fan.data(), frame.width, frame.height, frame.width, png); }, fast_bytes);
  const double cv_ms = encodeMs([&] { return encodePng(fan, png); }, cv_bytes);
  const double zlib_ms = encodeMs([&] { return encodePng(fan, PngOptions{6, false}); }, zlib_bytes);

  report["dataset_images_timed"] = n;
  report["dataset_images_per_s"] = double(n) / dataset;
  report["dataset_render_only_fps"] = double(n) / render;
  report["dataset_to_render_ratio"] = render / dataset;
  report["dataset_png_encode_ms"] = fast_ms;
  report["dataset_png_kib"] = double(fast_bytes) / 1024.0;
  report["dataset_png_opencv_same_level_ms"] = cv_ms;
  report["dataset_png_opencv_same_level_kib"] = double(cv_bytes) / 1024.0;
  report["dataset_png_opencv_zlib6_ms"] = zlib_ms;
  report["dataset_png_opencv_zlib6_kib"] = double(zlib_bytes) / 1024.0;
  report["dataset_checksum"] = sink;
}
const BenchRegistrar kDatasetBench{30, "dataset", datasetBench};

}  // namespace
}  // namespace flsim::cli
