#pragma once
// `flsim dataset`: renders the planned poses, labels them and writes Ultralytics OBB and
// classification datasets (plus optional DOTA labels), metadata, a manifest and previews.
//
// Bookkeeping (docs/dataset.md): every file is written to a temporary name and renamed. An
// image is finished when its fragment `.flsim-dataset/parts/<name>.json` exists; the fragment
// (its metadata line) is written after the image, label and classify files, so a kill at any
// moment leaves either a finished image or one that --resume renders again to the same bytes.
// metadata.jsonl, manifest.json, data.yaml and the previews are assembled from the plan and the
// fragments alone, in plan order, so they are byte-identical for any thread count, after any
// interruption, and after merging shards.
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flsim/dataset/dataset_config.h"
#include "flsim/dataset/image_labels.h"
#include "flsim/dataset/pose_plan.h"
#include "flsim/scene/ray_scene.h"
#include "flsim/sonar/renderer.h"

namespace flsim {

/// Part i (0-based) of N: the poses whose plan index is i modulo N.
struct ShardSpec {
  int index{0};
  int count{1};
};
/// Parses "i/N" with 0 <= i < N; throws Error naming `flag` otherwise.
ShardSpec parseShard(const std::string& text, const std::string& flag = "--shard");

struct RunOptions {
  bool resume{false};  // continue the dataset in the output directory
  ShardSpec shard;
  long stop_after{-1};                         // test and benchmark hook: render at most this many images, then return
                                               // without assembling (as if the run had been killed); < 0 = all
  std::function<void(long pending)> on_start;  // images this run will render
  std::function<void(long done, long total)> on_progress;  // called from worker threads
};

struct RunSummary {
  long planned{0};   // images of this shard in the plan
  long skipped{0};   // already finished (resume)
  long rendered{0};  // rendered by this run
  bool complete{false};
  nlohmann::json manifest;  // as written (empty when the run stopped early)
};

class DatasetGenerator {
 public:
  /// Validates the config against the scene and sonar, builds the ray scene and renderer and
  /// plans every pose. Throws Error (naming the key) before anything is written. `scene` must
  /// outlive the generator.
  DatasetGenerator(const Scene& scene, const SonarConfig& sonar, DatasetConfig config);
  ~DatasetGenerator();

  const PosePlan& plan() const { return plan_; }
  const FrameLabeler& labeler() const { return labeler_; }
  const DatasetConfig& config() const { return config_; }
  /// plan.json: config, classes, sonar, planning counts and the pose list.
  const std::string& planBytes() const { return plan_bytes_; }

  /// Writes (or, with resume, completes) the dataset in `out_dir`. Without resume the directory
  /// must not exist or be empty. Parallel over poses; the output does not depend on the thread
  /// count. Throws Error on I/O failure (the directory is then resumable).
  RunSummary run(const std::filesystem::path& out_dir, const RunOptions& options) const;

  /// Benchmark baseline: renders the first `count` planned poses the way run() does (parallel
  /// over poses, one frame per task) with no labelling, encoding or writing. Returns the number
  /// of asset echo pixels seen (so the work cannot be optimised away).
  long renderOnly(long count) const;

 private:
  struct Worker;
  std::unique_ptr<Worker> acquire() const;
  void release(std::unique_ptr<Worker> w) const;

  const Scene& scene_;
  SonarConfig sonar_;
  DatasetConfig config_;
  std::unique_ptr<RayScene> rays_;
  std::unique_ptr<SonarRenderer> renderer_;
  FrameLabeler labeler_;
  PosePlan plan_;
  std::string plan_bytes_;
  std::string sonar_hash_;
  struct Pool;
  std::unique_ptr<Pool> pool_;
};

/// `flsim dataset merge`: joins complete shard directories of one plan into `out_dir` (which must
/// not exist or be empty), all at once or not at all, byte-identical to the single-process run.
/// Files are hard-linked when possible, copied otherwise.
RunSummary mergeDatasetShards(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& shards);

}  // namespace flsim
