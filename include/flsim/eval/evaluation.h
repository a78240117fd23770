#pragma once
// Running the evaluation: the plan (every run of the protocol and the sweep, in a fixed order,
// each with its own seed), the runs of one shard (all of them when unsharded) in parallel from
// one render per mission, and the join of shards into the full set of outcomes. Everything that
// ends up in results.json, runs.csv, samples.csv, report.md and the plots is a pure function of
// the joined outcomes, so one process, any thread count and any sharding give the same bytes.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "flsim/dataset/dataset_generator.h"  // ShardSpec, parseShard: the same i/N as `flsim dataset`
#include "flsim/eval/eval_config.h"
#include "flsim/eval/run_scores.h"
#include "flsim/mission/mission_setup.h"
#include "flsim/util/staged_output.h"

namespace flsim {

/// One run: its cell, its place in the plan and its seed.
struct EvalJob {
  size_t index{0};  // position in the plan: fixes the order of every output
  RunMode mode{RunMode::kLocalization};
  EvalMethod method{EvalMethod::kSad};
  size_t mission{0};        // index into EvalPlan::missions
  size_t run{0};            // 0 .. runs - 1 of its cell
  int sweep_parameter{-1};  // -1: the main table; else a SweepParameter
  size_t sweep_value{0};    // index into that parameter's values
  uint64_t seed{0};
};

/// Everything that fixes the runs and the report, without the missions themselves: the shards
/// of one evaluation must have equal plans (planJson), and the report is written from it.
struct EvalPlan {
  std::vector<int> missions;  // numbers (1, 2, 3: the paper's)
  std::vector<std::string> mission_files;
  std::vector<double> mission_distance_m;                // [m] ground-truth path length
  std::vector<double> mission_duration_s;                // [s]
  std::vector<std::vector<std::string>> mission_assets;  // asset names, for the failure classes
  std::vector<RunMode> modes;
  std::vector<EvalMethod> methods;
  size_t runs{0};
  uint64_t seed{0};
  EvalDefinitions definitions;
  SweepConfig sweep;
  size_t localization_particles{0}, tracking_particles{0};  // effective N of the main runs
  double localization_radius_m{0.0}, tracking_radius_m{0.0};
  nlohmann::json parameters;  // filter, detector, recogniser and sonar parameters used (metrics.json's)
  std::vector<EvalJob> jobs;  // main table (mode, method, mission, run), then the sweep
};

/// The plan of `config` on `setups` (one per config.missions entry, same order).
EvalPlan makeEvalPlan(const EvalConfig& config, const std::vector<const MissionSetup*>& setups);
nlohmann::json planJson(const EvalPlan& plan);
/// Rebuilds a plan from planJson (jobs recomputed); throws Error naming `where` when malformed.
EvalPlan planFromJson(const nlohmann::json& j, const std::string& where);

/// The seed of a run: a hash of (seed, mode, method, mission number, run index); sweep runs add
/// a tag, and use the same seeds at every point of a parameter (common random numbers: the
/// curves move with the parameter, not with the noise draws).
uint64_t evalRunSeed(uint64_t seed, RunMode mode, EvalMethod method, int mission, size_t run, bool sweep);

/// The options of one run: the config's base options with the job's mode, method, seed and
/// sweep value applied.
MissionOptions evalJobOptions(const EvalConfig& config, const EvalJob& job);

/// What is kept of one run.
struct RunOutcome {
  size_t job{0};
  uint64_t seed{0};
  size_t particles{0};
  RunScores scores;  // samples are kept for main-table runs only (sweep runs: scores alone)
  double final_position_error_m{0.0}, final_yaw_error_rad{0.0};
  double max_position_error_m{0.0}, max_abs_yaw_error_rad{0.0};  // over the samples
  Pose2 final_truth, final_estimate;
  // Why a failed run failed, from its final pose (docs/eval.md): "mirrored twin" (the pose
  // rotated by pi about an asset), "rotated about <asset>", "yaw only", "lost"; "" on success.
  std::string failure;
  double wall_time_s{0.0};  // [s] timing only: never in results.json or runs.csv
};

/// Why a failed run failed (docs/eval.md "Failure classes"), first match: "yaw only" (the last
/// sample is within the position bound), "near miss" (final error < 2 x the bound), "mirrored
/// twin" (the final estimate is the true pose rotated by pi +- 20 deg about an asset: same
/// distance within 2 m, heading error = rotation within 0.5 rad), "rotated about <asset>" (the
/// same rigid rotation by another angle), "lost".
std::string classifyFailure(const Scene& scene, const RunScores& scores, const Pose2& truth, const Pose2& estimate,
                            const EvalDefinitions& definitions);

/// A localization map plot kept as a candidate for the report's example figures.
struct ExampleFigure {
  size_t mission{0};
  bool failed{false};  // false: the converging example; true: a failed run
  long rank{0};        // preference (lower first), then job index: the join keeps the minimum
  size_t job{0};
  std::string png;  // encoded PNG
};

/// The runs of one shard.
struct ShardResult {
  EvalPlan plan;
  ShardSpec shard;
  std::vector<RunOutcome> outcomes;  // the shard's jobs (index % N == i) in plan order
  std::vector<ExampleFigure> examples;
  std::vector<double> render_time_s;  // [s] per mission (0 when the shard had no run of it)
  double runs_time_s{0.0};            // [s] wall time of the parallel runs
};

/// Runs the shard's jobs: renders each mission it needs once (renderMissionFrames), then every
/// run in parallel (TBB, one task per run) from the cached frames; re-runs the chosen example
/// runs for their map plots. `on_progress(done, total)` is called from worker threads.
ShardResult runEvalShard(const EvalConfig& config, const std::vector<const MissionSetup*>& setups, ShardSpec shard,
                         const std::function<void(long done, long total)>& on_progress = {});

/// A shard directory: shard.json (plan, shard, outcomes at full precision) and examples/*.png.
void writeShard(const ShardResult& shard, StagedOutput& out);
/// Every file writeShard may write for `plan` (a mission's examples under either name).
std::vector<std::string> shardOutputNames(const EvalPlan& plan);
ShardResult readShard(const std::filesystem::path& dir);

/// Every outcome of the plan (by job index) and the chosen example figures.
struct EvalResults {
  EvalPlan plan;
  std::vector<RunOutcome> outcomes;     // outcomes[k].job == k
  std::vector<ExampleFigure> examples;  // at most one converging and one failed per mission
  std::vector<double> render_time_s;    // [s] summed over shards
  double runs_time_s{0.0};
  int shards{1};
};

/// Joins shards: they must share one plan (same count N, each index once) and cover every job.
/// Throws Error naming the offending shard (`names[i]` names shards[i] in messages).
EvalResults joinShards(std::vector<ShardResult> shards, const std::vector<std::string>& names);

}  // namespace flsim
