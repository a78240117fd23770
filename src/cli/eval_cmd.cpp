// `flsim eval` and `flsim eval merge`: the paper's localization and tracking experiments
// (Sec. IV) on flsim's plant, side by side with its Table I, plus a sweep. Thin: flags and
// config -> flsim/eval.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>

#include "commands.h"
#include "flsim/eval/eval_report.h"
#include "flsim/eval/evaluation.h"
#include "flsim/util/error.h"
#include "flsim/util/staged_output.h"

namespace fs = std::filesystem;

namespace flsim::cli {
namespace {

// The threads the runs use: the cores, or fewer under --threads (a tbb::global_control limit,
// which the arena's max_concurrency() does not report).
int workerThreads() {
  return std::min(tbb::this_task_arena::max_concurrency(),
                  int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
}

struct EvalArgs {
  std::string config, out, missions, modes, methods, shard, sonar, missions_dir;
  long runs{kNotGiven}, seed{kNotGiven}, sweep_runs{kNotGiven};
  bool sweep{false};
};

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

void printTable(const EvalResults& r) {
  const EvalPlan& p = r.plan;
  for (RunMode mode : p.modes) {
    std::printf("  %s:\n", runModeName(mode));
    for (EvalMethod method : p.methods) {
      std::printf("    %-12s", evalMethodName(method));
      for (size_t m = 0; m < p.missions.size(); ++m) {
        const CellSummary c = *summarizeCell(r, mode, method, m);
        std::printf("  %s %zu/%zu", evalMissionName(p.missions[m]).c_str(), c.successes, c.runs);
        if (c.accuracy_mean_m) std::printf(" (%.2f +- %.2f m)", *c.accuracy_mean_m, *c.accuracy_std_m);
      }
      std::printf("\n");
    }
  }
  for (const std::string& f : expectedScienceFindings(r)) std::printf("  %s\n", f.c_str());
}

void runEval(const EvalArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything that can fail on input is checked before any output exists.
  EvalConfig config = a.config.empty() ? EvalConfig{} : loadEvalConfig(a.config);
  if (!a.missions_dir.empty()) {
    std::error_code ec;
    require(std::filesystem::is_directory(a.missions_dir, ec), "--missions-dir: no directory " + a.missions_dir);
    config.missions_dir = a.missions_dir;
  }
  if (!a.missions.empty()) config.missions = parseMissionList(a.missions, "--missions");
  if (!a.modes.empty()) config.modes = parseModeList(a.modes, "--modes");
  if (!a.methods.empty()) config.methods = parseMethodList(a.methods, "--methods");
  if (a.runs != kNotGiven) {
    require(a.runs >= 1 && a.runs <= 100000, "--runs: must be in [1, 100000], got " + std::to_string(a.runs));
    config.runs = size_t(a.runs);
  }
  if (a.seed != kNotGiven) config.seed = uint64_t(a.seed);
  if (!a.sonar.empty()) config.sonar_path = a.sonar;
  if (a.sweep) config.sweep.enabled = true;
  if (a.sweep_runs != kNotGiven) {
    require(a.sweep_runs >= 1 && a.sweep_runs <= 100000,
            "--sweep-runs: must be in [1, 100000], got " + std::to_string(a.sweep_runs));
    config.sweep.runs = size_t(a.sweep_runs);
  }
  config.validate("eval");
  const ShardSpec shard = a.shard.empty() ? ShardSpec{} : parseShard(a.shard);
  std::vector<std::unique_ptr<MissionSetup>> owned;
  std::vector<const MissionSetup*> setups;
  for (int n : config.missions) {
    owned.push_back(loadMissionSetup(evalMissionPath(n, config.missions_dir, "--missions"), config.sonar_path));
    setups.push_back(owned.back().get());
  }
  StagedOutput out(a.out);
  const EvalPlan plan = makeEvalPlan(config, setups);
  out.requirePlaceable(shard.count > 1 ? shardOutputNames(plan) : evalOutputNames(plan));

  const size_t jobs = plan.jobs.size();
  std::printf("flsim eval: %zu runs (%zu modes x %zu methods x %zu missions x %zu%s)%s, %d threads\n",
              (jobs + size_t(shard.count) - 1 - size_t(shard.index)) / size_t(shard.count), config.modes.size(),
              config.methods.size(), config.missions.size(), config.runs,
              config.sweep.enabled ? ", plus the sweep" : "", shard.count > 1 ? (", shard " + a.shard).c_str() : "",
              workerThreads());
  std::fflush(stdout);
  // Progress on stderr: a line every 10 s and at the end (runs finish in any order).
  std::mutex mutex;
  auto last = std::chrono::steady_clock::now();
  ShardResult result = runEvalShard(config, setups, shard, [&](long done, long total) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto now = std::chrono::steady_clock::now();
    if (done < total && std::chrono::duration<double>(now - last).count() < 10.0) return;
    last = now;
    std::fprintf(stderr, "flsim eval: %ld/%ld runs (%.0f s)\n", done, total,
                 std::chrono::duration<double>(now - t0).count());
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (shard.count > 1) {
    writeShard(result, out);
    out.commit();
    std::printf("flsim eval: wrote shard %s to %s in %.1f s; join the shards with `flsim eval merge`\n",
                a.shard.c_str(), out.destination().string().c_str(), wall);
    return;
  }
  const EvalResults joined = joinShards({std::move(result)}, {a.out});
  writeEvalOutputs(joined, out, {{"wall_time_s", wall}, {"threads", workerThreads()}});
  out.commit();
  printTable(joined);
  double render = 0.0;
  for (double t : joined.render_time_s) render += t;
  std::printf("flsim eval: wrote %s in %.1f s (rendering %.1f s, runs %.1f s)\n", out.destination().string().c_str(),
              wall, render, joined.runs_time_s);
}

void runMerge(const MergeArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ShardResult> shards;
  for (const std::string& d : a.shards) shards.push_back(readShard(d));
  const EvalResults joined = joinShards(std::move(shards), a.shards);
  StagedOutput out(a.out);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeEvalOutputs(joined, out, {{"merge_time_s", wall}});
  out.commit();
  printTable(joined);
  std::printf("flsim eval merge: wrote %s from %zu shards (%zu runs)\n", out.destination().string().c_str(),
              a.shards.size(), joined.outcomes.size());
}

void addEvalCommand(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  auto m = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "run the paper's localization and tracking experiments (Table I, Fig. 6) and a perception sweep");
  cmd->add_option("--out", a->out, "output directory (written all-or-nothing)");
  cmd->add_option("--config", a->config, "eval config YAML (docs/eval.md); flags override it");
  cmd->add_option("--runs", a->runs, "runs per (mode, method, mission) (default 10)");
  cmd->add_option("--missions", a->missions, "mission numbers, e.g. 1,2,3 (default); mission N is missionN.yaml");
  cmd->add_option("--missions-dir", a->missions_dir, "directory of missionN.yaml (default scenes)");
  cmd->add_option("--modes", a->modes, "localization,tracking (default both)");
  cmd->add_option("--methods", a->methods, "PF-SAD,PF-SAD+PRec,PF-SAD+SR,PF-SAD+PRec+SR (default all four)");
  addSeedOption(cmd, a->seed, "seed of the evaluation; every run's seed is a hash of it (default 1)");
  cmd->add_option("--sonar", a->sonar, "sonar YAML file (default: Tritech Gemini 720i)");
  cmd->add_flag("--sweep", a->sweep, "also sweep detector noise, miss rate, PRec confusion and particle count");
  cmd->add_option("--sweep-runs", a->sweep_runs, "runs per sweep point, method and mission (default 5)");
  cmd->add_option("--shard", a->shard, "run part i of N (0-based, i/N); join the parts with `flsim eval merge`");

  CLI::App* merge =
      cmd->add_subcommand("merge", "join shard directories into one evaluation, byte-identical to one run");
  merge->add_option("--out", m->out, "output directory (written all-or-nothing)")->required();
  merge->add_option("shards", m->shards, "shard directories written with --shard i/N")->required();
  merge->callback([m] { runMerge(*m); });

  cmd->callback([a, merge] {
    if (merge->parsed()) return;
    if (a->out.empty()) throw CLI::RequiredError("--out");
    runEval(*a);
  });
}
const CommandRegistrar kRegistrar{60, addEvalCommand};

}  // namespace
}  // namespace flsim::cli
