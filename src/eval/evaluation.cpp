#include "flsim/eval/evaluation.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "flsim/mission/mission_frames.h"
#include "flsim/mission/mission_report.h"
#include "flsim/mission/mission_run.h"
#include "flsim/util/error.h"
#include "flsim/util/hash.h"
#include "flsim/util/image_io.h"
#include "flsim/util/json_reason.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace flsim {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

constexpr uint64_t kMainTag = 0xe7a1, kSweepTag = 0x5eeb;

std::vector<EvalJob> planJobs(const EvalPlan& p) {
  std::vector<EvalJob> jobs;
  auto add = [&](RunMode mode, EvalMethod method, size_t m, size_t run, int param, size_t value) {
    EvalJob j;
    j.index = jobs.size();
    j.mode = mode;
    j.method = method;
    j.mission = m;
    j.run = run;
    j.sweep_parameter = param;
    j.sweep_value = value;
    j.seed = evalRunSeed(p.seed, mode, method, p.missions[m], run, param >= 0);
    jobs.push_back(j);
  };
  for (RunMode mode : p.modes)
    for (EvalMethod method : p.methods)
      for (size_t m = 0; m < p.missions.size(); ++m)
        for (size_t r = 0; r < p.runs; ++r) add(mode, method, m, r, -1, 0);
  if (p.sweep.enabled)
    for (int k = 0; k < kNumSweepParameters; ++k)
      for (size_t v = 0; v < p.sweep.values(SweepParameter(k)).size(); ++v)
        for (EvalMethod method : p.sweep.methods)
          for (size_t m = 0; m < p.missions.size(); ++m)
            for (size_t r = 0; r < p.sweep.runs; ++r) add(p.sweep.mode, method, m, r, k, v);
  return jobs;
}

RunOutcome scoreOutcome(const MissionSetup& setup, const EvalPlan& plan, const EvalJob& job, const MissionResult& r) {
  RunOutcome o;
  o.job = job.index;
  o.seed = job.seed;
  o.particles = r.particles;
  o.scores = scoreRun(r.steps, plan.definitions);
  const RunScores& s = o.scores;
  for (size_t i = 0; i < s.distance_m.size(); ++i) {
    o.max_position_error_m = std::max(o.max_position_error_m, s.position_error_m[i]);
    o.max_abs_yaw_error_rad = std::max(o.max_abs_yaw_error_rad, std::abs(s.yaw_error_rad[i]));
  }
  if (!r.steps.empty()) {
    o.final_position_error_m = r.steps.back().position_error_m;
    o.final_yaw_error_rad = r.steps.back().yaw_error_rad;
    o.final_truth = r.steps.back().truth;
    o.final_estimate = r.steps.back().estimate;
  }
  if (!s.success) o.failure = classifyFailure(setup.scene(), s, o.final_truth, o.final_estimate, plan.definitions);
  if (job.sweep_parameter >= 0) {
    o.scores.distance_m.clear();
    o.scores.position_error_m.clear();
    o.scores.yaw_error_rad.clear();
  }
  o.wall_time_s = r.metrics.wall_time_s;
  return o;
}

json pose2ToJson(const Pose2& p) {
  return json::array({p.x, p.y, p.yaw});
}
Pose2 pose2FromJson(const json& j) {
  return Pose2{j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

json outcomeJson(const RunOutcome& o) {
  const RunScores& s = o.scores;
  return {{"job", o.job},
          {"seed", o.seed},
          {"particles", o.particles},
          {"success", s.success},
          {"convergence_sample", s.convergence_sample},
          {"convergence_distance_m", s.convergence_distance_m},
          {"accuracy_mean_m", s.accuracy_mean_m},
          {"accuracy_std_m", s.accuracy_std_m},
          {"samples_distance_m", s.distance_m},
          {"samples_position_error_m", s.position_error_m},
          {"samples_yaw_error_rad", s.yaw_error_rad},
          {"final_position_error_m", o.final_position_error_m},
          {"final_yaw_error_rad", o.final_yaw_error_rad},
          {"max_position_error_m", o.max_position_error_m},
          {"max_abs_yaw_error_rad", o.max_abs_yaw_error_rad},
          {"final_truth", pose2ToJson(o.final_truth)},
          {"final_estimate", pose2ToJson(o.final_estimate)},
          {"failure", o.failure},
          {"wall_time_s", o.wall_time_s}};
}

RunOutcome outcomeFromJson(const json& j) {
  RunOutcome o;
  o.job = j.at("job").get<size_t>();
  o.seed = j.at("seed").get<uint64_t>();
  o.particles = j.at("particles").get<size_t>();
  RunScores& s = o.scores;
  s.success = j.at("success").get<bool>();
  s.convergence_sample = j.at("convergence_sample").get<long>();
  s.convergence_distance_m = j.at("convergence_distance_m").get<double>();
  s.accuracy_mean_m = j.at("accuracy_mean_m").get<double>();
  s.accuracy_std_m = j.at("accuracy_std_m").get<double>();
  s.distance_m = j.at("samples_distance_m").get<std::vector<double>>();
  s.position_error_m = j.at("samples_position_error_m").get<std::vector<double>>();
  s.yaw_error_rad = j.at("samples_yaw_error_rad").get<std::vector<double>>();
  require(s.position_error_m.size() == s.distance_m.size() && s.yaw_error_rad.size() == s.distance_m.size(),
          "malformed: run " + std::to_string(o.job) + ": its sample lists differ in length");
  o.final_position_error_m = j.at("final_position_error_m").get<double>();
  o.final_yaw_error_rad = j.at("final_yaw_error_rad").get<double>();
  o.max_position_error_m = j.at("max_position_error_m").get<double>();
  o.max_abs_yaw_error_rad = j.at("max_abs_yaw_error_rad").get<double>();
  o.final_truth = pose2FromJson(j.at("final_truth"));
  o.final_estimate = pose2FromJson(j.at("final_estimate"));
  o.failure = j.at("failure").get<std::string>();
  o.wall_time_s = j.at("wall_time_s").get<double>();
  return o;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  require(bool(in), p.string() + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Example maps: clouds kept at this many evenly spaced frames, of which pickSnapshots shows six.
constexpr int kExampleSnapshots = 100;  // MissionOptions allows at most 100

// Six clouds that show the convergence: the first, the last two before the convergence
// distance, the first after it, and two evenly spaced up to the end. Without convergence
// (`convergence_m` < 0), six evenly spaced.
std::vector<ParticleSnapshot> pickSnapshots(const std::vector<ParticleSnapshot>& all, double convergence_m) {
  if (all.size() <= 6) return all;
  std::vector<size_t> idx;
  const size_t last = all.size() - 1;
  if (convergence_m < 0) {
    for (size_t k = 0; k < 6; ++k) idx.push_back(size_t(std::llround(double(k) * double(last) / 5.0)));
  } else {
    size_t c = 0;
    while (c < last && all[c].distance_m < convergence_m) ++c;
    idx = {0, c >= 2 ? c - 2 : 0, c >= 1 ? c - 1 : 0, c, c + (last - c) / 2, last};
  }
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  std::vector<ParticleSnapshot> out;
  for (size_t i : idx) out.push_back(all[i]);
  return out;
}

std::string exampleFileName(const EvalPlan& plan, size_t mission, bool failed) {
  return "examples/" + evalMissionName(plan.missions[mission]) + (failed ? "_failed.png" : "_example.png");
}

}  // namespace

std::string classifyFailure(const Scene& scene, const RunScores& s, const Pose2& truth, const Pose2& est,
                            const EvalDefinitions& d) {
  if (!s.position_error_m.empty() && s.position_error_m.back() < d.success_error_m) return "yaw only";
  const double e = std::hypot(est.x - truth.x, est.y - truth.y);
  if (e < 2.0 * d.success_error_m) return "near miss";
  // A rigid rotation of the true pose about an asset: the same distance from it (within 2 m),
  // and a heading error equal to the rotation angle (within 0.5 rad). SAD pins the box centre
  // and leaves exactly this freedom; a rotation by about pi (within 20 deg) is the mirrored twin.
  long best = -1;
  double best_fit = 2.0, best_phi = 0.0;
  for (size_t j = 0; j < scene.assets.size(); ++j) {
    const Vector3 a = scene.assets[j].pose().translation();
    const double rt = std::hypot(truth.x - a.x(), truth.y - a.y()), re = std::hypot(est.x - a.x(), est.y - a.y());
    if (rt < 1.0 || std::abs(re - rt) >= best_fit) continue;
    const double phi =
        wrapAngle(std::atan2(est.y - a.y(), est.x - a.x()) - std::atan2(truth.y - a.y(), truth.x - a.x()));
    if (std::abs(wrapAngle(est.yaw - truth.yaw - phi)) >= 0.5) continue;
    best = long(j), best_fit = std::abs(re - rt), best_phi = phi;
  }
  if (best < 0) return "lost";
  if (std::abs(wrapAngle(best_phi - kPi)) < degToRad(20.0)) return "mirrored twin";
  return "rotated about " + scene.assets[size_t(best)].spec.name;
}

uint64_t evalRunSeed(uint64_t seed, RunMode mode, EvalMethod method, int mission, size_t run, bool sweep) {
  // A resetting method shares its paper counterpart's seeds: the same INS errors and perception
  // draws, so the two rows are a paired comparison.
  return hashKeys(hashKeys(seed, sweep ? kSweepTag : kMainTag, uint64_t(mode) + 1, uint64_t(paperMethod(method)) + 1),
                  uint64_t(mission), uint64_t(run));
}

MissionOptions evalJobOptions(const EvalConfig& config, const EvalJob& job) {
  MissionOptions o = config.run;
  o.mode = job.mode;
  o.observations = methodObservations(job.method);
  if (methodResets(job.method)) {
    o.pf.sensor_reset.enabled = true;
    if (o.pf.sad.outlier_distance == 0.0) o.pf.sad.outlier_distance = kEvalOutlierDistance;
  }
  o.seed = job.seed;
  if (job.sweep_parameter >= 0) {
    const SweepParameter p = SweepParameter(job.sweep_parameter);
    const double v = config.sweep.values(p).at(job.sweep_value);
    switch (p) {
      case SweepParameter::kDetectorNoise:
        o.detector.center_noise_px *= v;
        o.detector.angle_noise_rad *= v;
        break;
      case SweepParameter::kMissProbability:
        o.detector.miss_probability = v;
        break;
      case SweepParameter::kWrongRegionProbability:
        o.place.wrong_region_probability = v;
        break;
      case SweepParameter::kParticles:
        o.particles = size_t(v);
        break;
    }
  }
  // Only the example re-runs need particle clouds; they set their own.
  o.particle_snapshots = 0;
  return o;
}

EvalPlan makeEvalPlan(const EvalConfig& config, const std::vector<const MissionSetup*>& setups) {
  config.validate("eval");
  require(setups.size() == config.missions.size(), "eval: one mission setup per mission number needed");
  EvalPlan p;
  p.missions = config.missions;
  for (const MissionSetup* s : setups) {
    p.mission_files.push_back(s->mission().source);
    p.mission_distance_m.push_back(s->truth().distance());
    p.mission_duration_s.push_back(s->truth().duration());
    std::vector<std::string> names;
    for (const AssetModel& a : s->scene().assets) names.push_back(a.spec.name);
    p.mission_assets.push_back(names);
  }
  p.modes = config.modes;
  p.methods = config.methods;
  p.runs = config.runs;
  p.seed = config.seed;
  p.definitions = config.definitions;
  p.sweep = config.sweep;
  MissionOptions o = config.run;
  o.mode = RunMode::kLocalization;
  p.localization_particles = o.effectiveParticles();
  p.localization_radius_m = o.effectiveInitRadius();
  o.mode = RunMode::kTracking;
  p.tracking_particles = o.effectiveParticles();
  p.tracking_radius_m = o.effectiveInitRadius();
  // The parameters exactly as `flsim mission` reports them in metrics.json.
  MissionResult probe;
  probe.options = config.run;
  const json m = metricsJson(*setups.front(), probe);
  p.parameters = {{"pf", m.at("pf")},
                  {"detector", m.at("detector")},
                  {"place_recognizer", m.at("place_recognizer")},
                  {"sonar", m.at("sonar")},
                  {"init", {{"tracking_yaw_half_width_rad", config.run.tracking_yaw_half_width_rad}}}};
  p.jobs = planJobs(p);
  return p;
}

json planJson(const EvalPlan& p) {
  json missions = json::array();
  for (size_t m = 0; m < p.missions.size(); ++m)
    missions.push_back({{"number", p.missions[m]},
                        {"file", p.mission_files[m]},
                        {"distance_m", p.mission_distance_m[m]},
                        {"duration_s", p.mission_duration_s[m]},
                        {"assets", p.mission_assets[m]}});
  json modes = json::array(), methods = json::array();
  for (RunMode m : p.modes) modes.push_back(runModeName(m));
  for (EvalMethod m : p.methods) methods.push_back(evalMethodName(m));
  json sweep_methods = json::array();
  for (EvalMethod m : p.sweep.methods) sweep_methods.push_back(evalMethodName(m));
  json sweep = {{"enabled", p.sweep.enabled},
                {"mode", runModeName(p.sweep.mode)},
                {"runs", p.sweep.runs},
                {"methods", sweep_methods}};
  for (int k = 0; k < kNumSweepParameters; ++k)
    sweep[sweepParameterName(SweepParameter(k))] = p.sweep.values(SweepParameter(k));
  return {{"missions", missions},
          {"modes", modes},
          {"methods", methods},
          {"runs", p.runs},
          {"seed", p.seed},
          {"definitions",
           {{"sample_spacing_m", p.definitions.sample_spacing_m},
            {"success_error_m", p.definitions.success_error_m},
            {"success_yaw_rad", p.definitions.success_yaw_rad}}},
          {"sweep", sweep},
          {"localization", {{"particles", p.localization_particles}, {"init_radius_m", p.localization_radius_m}}},
          {"tracking", {{"particles", p.tracking_particles}, {"init_radius_m", p.tracking_radius_m}}},
          {"parameters", p.parameters},
          {"jobs", p.jobs.size()}};
}

EvalPlan planFromJson(const json& j, const std::string& where) {
  EvalPlan p;
  try {
    for (const json& m : j.at("missions")) {
      p.missions.push_back(m.at("number").get<int>());
      p.mission_files.push_back(m.at("file").get<std::string>());
      p.mission_distance_m.push_back(m.at("distance_m").get<double>());
      p.mission_duration_s.push_back(m.at("duration_s").get<double>());
      p.mission_assets.push_back(m.at("assets").get<std::vector<std::string>>());
    }
    for (const json& m : j.at("modes")) p.modes.push_back(parseRunMode(m.get<std::string>(), where + ": modes"));
    for (const json& m : j.at("methods"))
      p.methods.push_back(parseEvalMethod(m.get<std::string>(), where + ": methods"));
    p.runs = j.at("runs").get<size_t>();
    p.seed = j.at("seed").get<uint64_t>();
    const json& d = j.at("definitions");
    p.definitions.sample_spacing_m = d.at("sample_spacing_m").get<double>();
    p.definitions.success_error_m = d.at("success_error_m").get<double>();
    p.definitions.success_yaw_rad = d.at("success_yaw_rad").get<double>();
    const json& s = j.at("sweep");
    p.sweep.enabled = s.at("enabled").get<bool>();
    p.sweep.mode = parseRunMode(s.at("mode").get<std::string>(), where + ": sweep.mode");
    p.sweep.runs = s.at("runs").get<size_t>();
    p.sweep.methods.clear();
    for (const json& m : s.at("methods"))
      p.sweep.methods.push_back(parseEvalMethod(m.get<std::string>(), where + ": sweep.methods"));
    for (int k = 0; k < kNumSweepParameters; ++k)
      p.sweep.values(SweepParameter(k)) = s.at(sweepParameterName(SweepParameter(k))).get<std::vector<double>>();
    p.localization_particles = j.at("localization").at("particles").get<size_t>();
    p.localization_radius_m = j.at("localization").at("init_radius_m").get<double>();
    p.tracking_particles = j.at("tracking").at("particles").get<size_t>();
    p.tracking_radius_m = j.at("tracking").at("init_radius_m").get<double>();
    p.parameters = j.at("parameters");
  } catch (const json::exception& e) {
    throw Error(where + ": malformed plan: " + e.what());
  }
  p.jobs = planJobs(p);
  require(j.value("jobs", size_t(0)) == p.jobs.size(), where + ": malformed plan: job count differs");
  return p;
}

ShardResult runEvalShard(const EvalConfig& config, const std::vector<const MissionSetup*>& setups, ShardSpec shard,
                         const std::function<void(long, long)>& on_progress) {
  require(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count, "eval: bad shard");
  ShardResult out;
  out.plan = makeEvalPlan(config, setups);
  out.shard = shard;
  const EvalPlan& plan = out.plan;
  std::vector<EvalJob> mine;
  for (const EvalJob& j : plan.jobs)
    if (j.index % size_t(shard.count) == size_t(shard.index)) mine.push_back(j);

  // One render per mission this shard runs.
  std::vector<MissionFrames> frames(plan.missions.size());
  out.render_time_s.assign(plan.missions.size(), 0.0);
  for (size_t m = 0; m < plan.missions.size(); ++m) {
    const bool needed = std::any_of(mine.begin(), mine.end(), [&](const EvalJob& j) { return j.mission == m; });
    if (!needed) continue;
    frames[m] = renderMissionFrames(*setups[m]);
    out.render_time_s[m] = frames[m].render_time_s;
  }

  // Every run, in parallel; results land at their index, so the order is the plan's.
  out.outcomes.resize(mine.size());
  std::atomic<long> done{0};
  const auto t0 = Clock::now();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, mine.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const EvalJob& job = mine[i];
      const MissionResult res = runMission(*setups[job.mission], evalJobOptions(config, job), {}, &frames[job.mission]);
      out.outcomes[i] = scoreOutcome(*setups[job.mission], plan, job, res);
      const long d = ++done;
      if (on_progress) on_progress(d, long(mine.size()));
    }
  });
  out.runs_time_s = seconds(t0, Clock::now());

  // Example figures (main-table localization runs): per mission the converging example (a
  // successful PF-SAD+PRec run first, then any successful run, then any run) and the first
  // failed run. Keys are (rank, job): the minimum over shards is the minimum over all runs.
  for (size_t m = 0; m < plan.missions.size(); ++m) {
    const RunOutcome* best[2] = {nullptr, nullptr};
    long best_rank[2] = {0, 0};
    for (const RunOutcome& o : out.outcomes) {
      const EvalJob& j = plan.jobs[o.job];
      if (j.mission != m || j.sweep_parameter >= 0 || j.mode != RunMode::kLocalization) continue;
      const long rank = o.scores.success ? (j.method == EvalMethod::kSadPrec ? 0 : 1) : 2;
      if (!best[0] || rank < best_rank[0]) best[0] = &o, best_rank[0] = rank;
      if (!o.scores.success && !best[1]) best[1] = &o;
    }
    for (int kind = 0; kind < 2; ++kind) {
      if (!best[kind]) continue;
      const EvalJob& job = plan.jobs[best[kind]->job];
      MissionOptions options = evalJobOptions(config, job);
      options.particle_snapshots = kExampleSnapshots;
      MissionResult res = runMission(*setups[m], options, {}, &frames[m]);
      const RunOutcome& o = *best[kind];
      res.snapshots = pickSnapshots(res.snapshots, o.scores.success ? o.scores.convergence_distance_m : -1.0);
      Plot plot = missionMapPlot(*setups[m], res);
      char tail[200];
      if (o.scores.success)
        std::snprintf(tail, sizeof tail, " run %zu: converged after %.0f m", job.run, o.scores.convergence_distance_m);
      else
        std::snprintf(tail, sizeof tail, " run %zu: failed, %s, %.1f m off", job.run, o.failure.c_str(),
                      o.final_position_error_m);
      plot.title = evalMissionName(plan.missions[m]) + " localization, " + evalMethodName(job.method) + tail;
      plot.width_px = 1300;  // room for the title; the map keeps its aspect
      ExampleFigure e;
      e.mission = m;
      e.failed = kind == 1;
      e.rank = kind == 0 ? best_rank[0] : 0;
      e.job = job.index;
      e.png = encodePng(renderPlot(plot));
      out.examples.push_back(std::move(e));
    }
  }
  return out;
}

void writeShard(const ShardResult& s, StagedOutput& out) {
  json outcomes = json::array();
  for (const RunOutcome& o : s.outcomes) outcomes.push_back(outcomeJson(o));
  json examples = json::array();
  for (const ExampleFigure& e : s.examples) {
    const std::string file = exampleFileName(s.plan, e.mission, e.failed);
    writeFileAtomic(out.path(file), e.png);
    examples.push_back(
        {{"mission", e.mission}, {"failed", e.failed}, {"rank", e.rank}, {"job", e.job}, {"file", file}});
  }
  const json j = {
      {"format", "flsim-eval-shard-1"}, {"shard", std::to_string(s.shard.index) + "/" + std::to_string(s.shard.count)},
      {"plan", planJson(s.plan)},       {"outcomes", outcomes},
      {"examples", examples},           {"render_time_s", s.render_time_s},
      {"runs_time_s", s.runs_time_s}};
  writeFileAtomic(out.path("shard.json"), j.dump(1) + "\n");
}

std::vector<std::string> shardOutputNames(const EvalPlan& plan) {
  std::vector<std::string> names{"shard.json"};
  if (std::find(plan.modes.begin(), plan.modes.end(), RunMode::kLocalization) != plan.modes.end())
    for (size_t m = 0; m < plan.missions.size(); ++m)
      for (const bool failed : {false, true}) names.push_back(exampleFileName(plan, m, failed));
  return names;
}

ShardResult readShard(const fs::path& dir) {
  const fs::path file = dir / "shard.json";
  std::error_code ec;
  require(fs::is_regular_file(file, ec),
          dir.string() + ": not an eval shard (no shard.json; write one with --shard i/N)");
  json j;
  try {
    j = json::parse(readFile(file));
  } catch (const json::exception& e) {
    throw Error(file.string() + ": not JSON: " + jsonReason(e));
  }
  require(j.is_object() && j.value("format", "") == "flsim-eval-shard-1", file.string() + ": unknown format");
  ShardResult s;
  try {
    s.shard = parseShard(j.at("shard").get<std::string>(), file.string() + ": shard");
    s.plan = planFromJson(j.at("plan"), file.string());
    for (const json& o : j.at("outcomes")) {
      try {
        s.outcomes.push_back(outcomeFromJson(o));
      } catch (const Error& e) {
        throw Error(file.string() + ": " + e.what());
      }
    }
    for (const json& e : j.at("examples")) {
      ExampleFigure x;
      x.mission = e.at("mission").get<size_t>();
      x.failed = e.at("failed").get<bool>();
      x.rank = e.at("rank").get<long>();
      x.job = e.at("job").get<size_t>();
      require(x.mission < s.plan.missions.size(), file.string() + ": malformed: example of mission " +
                                                      std::to_string(x.mission) + " of " +
                                                      std::to_string(s.plan.missions.size()));
      x.png = readFile(dir / e.at("file").get<std::string>());
      s.examples.push_back(std::move(x));
    }
    s.render_time_s = j.at("render_time_s").get<std::vector<double>>();
    s.runs_time_s = j.at("runs_time_s").get<double>();
  } catch (const json::exception& e) {
    throw Error(file.string() + ": malformed: " + jsonReason(e));
  }
  return s;
}

EvalResults joinShards(std::vector<ShardResult> shards, const std::vector<std::string>& names) {
  require(!shards.empty(), "eval merge: no shards given");
  require(names.size() == shards.size(), "eval merge: one name per shard");
  const json plan0 = planJson(shards[0].plan);
  const int n = shards[0].shard.count;
  std::vector<int> seen(size_t(n), -1);
  for (size_t i = 0; i < shards.size(); ++i) {
    const ShardSpec& s = shards[i].shard;
    require(s.count == n, names[i] + ": is shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " but " +
                              names[0] + " is one of " + std::to_string(n));
    require(planJson(shards[i].plan) == plan0,
            names[i] + ": was written with another eval config than " + names[0] + " (plans differ)");
    require(seen[size_t(s.index)] < 0, names[i] + ": shard " + std::to_string(s.index) + "/" + std::to_string(n) +
                                           " given twice (also " + names[size_t(std::max(0, seen[size_t(s.index)]))] +
                                           ")");
    seen[size_t(s.index)] = int(i);
  }
  for (int k = 0; k < n; ++k)
    require(seen[size_t(k)] >= 0, "eval merge: shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing");

  EvalResults r;
  r.plan = std::move(shards[0].plan);
  r.shards = n;
  const size_t jobs = r.plan.jobs.size();
  r.outcomes.resize(jobs);
  std::vector<char> have(jobs, 0);
  r.render_time_s.assign(r.plan.missions.size(), 0.0);
  std::vector<const ExampleFigure*> best(2 * r.plan.missions.size(), nullptr);
  for (size_t i = 0; i < shards.size(); ++i) {
    for (RunOutcome& o : shards[i].outcomes) {
      require(o.job < jobs && o.job % size_t(n) == size_t(shards[i].shard.index) && !have[o.job],
              names[i] + ": unexpected run " + std::to_string(o.job));
      have[o.job] = 1;
      r.outcomes[o.job] = std::move(o);
    }
    for (size_t m = 0; m < r.render_time_s.size() && m < shards[i].render_time_s.size(); ++m)
      r.render_time_s[m] += shards[i].render_time_s[m];
    r.runs_time_s += shards[i].runs_time_s;
    for (const ExampleFigure& e : shards[i].examples) {
      require(e.mission < r.plan.missions.size(), names[i] + ": bad example figure");
      const ExampleFigure*& b = best[2 * e.mission + (e.failed ? 1 : 0)];
      if (!b || e.rank < b->rank || (e.rank == b->rank && e.job < b->job)) b = &e;
    }
  }
  for (size_t k = 0; k < jobs; ++k)
    require(have[k], "eval merge: run " + std::to_string(k) + " is in no shard (unfinished shard?)");
  for (const ExampleFigure* e : best)
    if (e) r.examples.push_back(*e);
  return r;
}

}  // namespace flsim
