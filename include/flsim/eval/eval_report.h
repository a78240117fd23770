#pragma once
// What `flsim eval` writes, as pure functions of the joined outcomes: per-cell summaries, the
// paper's Table I beside flsim's (report.md), results.json, runs.csv, samples.csv, the tracking
// error plots (the paper's Fig. 6), the example localization maps and the sweep plot. Timings go
// to timing.json only, so every other file is byte-identical for any thread count or sharding.
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "flsim/eval/evaluation.h"

namespace flsim {

/// The figures of one cell (mode, method, mission) over its runs.
struct CellSummary {
  size_t runs{0}, successes{0};
  double success_rate{0.0};                              // [0, 1]
  double success_ci95_low{0.0}, success_ci95_high{1.0};  // Wilson score interval of the rate (binomial)
  // Accuracy: mean and std of the position error over every sample from convergence on, pooled
  // over the successful runs (nullopt when none succeeded).
  std::optional<double> accuracy_mean_m, accuracy_std_m;
  std::optional<double> convergence_mean_m, convergence_median_m, convergence_max_m;  // successful runs
  // Over every sample of every run of the cell (tracking summaries).
  double position_error_min_m{0.0}, position_error_max_m{0.0}, position_error_mean_m{0.0};
  double yaw_error_min_rad{0.0}, yaw_error_max_rad{0.0}, yaw_error_mean_rad{0.0};
  double final_position_error_median_m{0.0};
  std::map<std::string, size_t> failures;  // failure class -> runs
};

/// Summary of the main-table runs of (mode, method, mission index); nullopt when the plan has
/// no such cell. Sweep runs: pass the parameter and value index.
std::optional<CellSummary> summarizeCell(const EvalResults& r, RunMode mode, EvalMethod method, size_t mission,
                                         int sweep_parameter = -1, size_t sweep_value = 0);

/// The 95 % Wilson score interval [low, high] of a success rate of `successes` in `runs` > 0.
std::pair<double, double> wilsonInterval95(size_t successes, size_t runs);

/// The paper's Table I (localization) for mission 1-3: success rate [0, 1], accuracy mean and
/// std [m]; nullopt for other missions.
struct PaperCell {
  double success_rate, accuracy_mean_m, accuracy_std_m;
};
std::optional<PaperCell> paperTableI(EvalMethod method, int mission);

/// results.json: {localization|tracking: {PF-SAD|PF-SAD+PRec: {missionN: {...}}}, sweep,
/// paper, definitions, plan, expected_science}.
nlohmann::json resultsJson(const EvalResults& r);
/// One row per run (main table and sweep), no timings.
std::string runsCsv(const EvalResults& r);
/// One row per metre sample of every main-table run.
std::string samplesCsv(const EvalResults& r);
/// The sentences comparing the outcome with the expected science, computed from the
/// numbers (empty when the plan lacks localization with both methods).
std::vector<std::string> expectedScienceFindings(const EvalResults& r);
/// report.md (figures referenced by their file names in the output directory).
std::string reportMarkdown(const EvalResults& r);

/// Tracking position and yaw error against distance (mean and 10-90 % band over the runs, one
/// line per method), two panels; empty when the plan has no tracking runs.
cv::Mat trackingErrorImage(const EvalResults& r, size_t mission);
/// Success rate against each swept parameter (one panel each, one line per method and
/// mission); empty without a sweep.
cv::Mat sweepImage(const EvalResults& r);

/// Writes report.md, results.json, runs.csv, samples.csv, the PNGs and timing.json into `out`
/// (staged: the caller commits). `extra_timing` is merged into timing.json.
void writeEvalOutputs(const EvalResults& r, StagedOutput& out, const nlohmann::json& extra_timing = {});
/// Every file writeEvalOutputs may write for `plan`: the tables, and the figures its modes,
/// missions and sweep can give (a mission's localization example under either name).
std::vector<std::string> evalOutputNames(const EvalPlan& plan);

}  // namespace flsim
